"""Simulated robot navigation (paper Section III-B) on a pymunk model of the iRobot Create.

The paper used the MATLAB createsim simulator; this is a 2-D rigid-body model of the same
robot (its size, wheelbase, speeds and sensors as createsim sets them): a disc with a
differential drive in an enclosure of static wall segments, four range sensors and a forward
camera that looks for a coloured beacon.

Physics: pymunk, in metres and seconds. The robot is a dynamic disc driven, as in pymunk's
top-down "tank" example, by a kinematic control body joined to it by a pivot joint (linear
drive) and a gear joint (rotation) with bounded forces: the robot is pushed, never placed, so
the collision solver keeps it out of every wall. ``collision_slop`` is set for metres.

Environment-centric state s: the pose (x, y, heading) discretised into nx x ny x n_headings
cells (15 x 15 x 8 in the paper), plus one absorbing "beacon touched" state (value 0, as the
grid world's goal cell); after touching the beacon the robot is put back at its start pose.
Agent-centric state d: the four ranges, each put into len(range_bins) + 1 bins, and the
beacon-in-view flag.
"""
import bisect
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pymunk
from pymunk._chipmunk import ffi, lib as chipmunk
import yaml

from ...errors import InputError
from ...schema import key
from .. import read_text, resolve_file
from ..tabular import NO_FEATURES, TabularEnv, pairs_of

ENCLOSURES_DIR = Path(__file__).resolve().parent / "enclosures"
FORWARD, BACKWARD, LEFT, RIGHT = range(4)
ACTION_NAMES = ("forward", "backward", "turn left", "turn right")
SENSOR_ANGLES = (0.0, 0.5 * math.pi, math.pi, 1.5 * math.pi)  # from the heading, anticlockwise
WALL_CATEGORY, ROBOT_CATEGORY = 0b01, 0b10
WALLS_ONLY = pymunk.ShapeFilter(mask=WALL_CATEGORY)
ROBOT_TYPE, WALL_TYPE = 1, 2
GEOMETRY_TOLERANCE = 1e-6  # metres: how close two wall ends must be to count as joined


# ------------------------------------------------------------------------------ enclosures
@dataclass(frozen=True)
class Enclosure:
    """Walls (segments x1, y1, x2, y2), the beacon (a segment on a wall), the start pose."""

    name: str
    walls: np.ndarray          # float64[n, 4]
    beacon: np.ndarray         # float64[4]: its end points, on one wall
    start: tuple               # (x, y, heading in radians)

    @property
    def bounds(self) -> tuple:
        """(x_min, y_min, x_max, y_max) of the walls: the area the grid discretises."""
        xs, ys = self.walls[:, [0, 2]], self.walls[:, [1, 3]]
        return float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max())


def resolve_enclosure_path(name_or_path: str) -> Path:
    """A shipped enclosure by name (``train``, ``test``) or a path to the user's own file."""
    return resolve_file(name_or_path, ENCLOSURES_DIR, ".yaml", "enclosure")


def _point_segment_distance(px, py, seg) -> float:
    x1, y1, x2, y2 = seg
    dx, dy = x2 - x1, y2 - y1
    length2 = dx * dx + dy * dy
    u = 0.0 if length2 == 0 else min(1.0, max(0.0, ((px - x1) * dx + (py - y1) * dy) / length2))
    return math.hypot(px - (x1 + u * dx), py - (y1 + u * dy))


def _inside(px, py, walls) -> bool:
    """Even-odd rule: a ray to +x crosses the closed wall outline an odd number of times."""
    crossings = 0
    for x1, y1, x2, y2 in walls:
        if (y1 > py) != (y2 > py):
            if px < x1 + (py - y1) * (x2 - x1) / (y2 - y1):
                crossings += 1
    return crossings % 2 == 1


def parse_enclosure(data, where: str, radius: float) -> Enclosure:
    """Validate an enclosure's data; any problem raises InputError naming ``where``.

    Checks: the walls close (every wall end meets another wall's end), the beacon lies along a
    wall, and the robot at its start pose is inside and clear of every wall.
    """
    if not isinstance(data, dict):
        raise InputError(where, "must be a mapping with keys walls, beacon, start")
    for name in ("walls", "beacon", "start"):
        if name not in data:
            raise InputError(where, f"missing key {name!r}")
    try:
        walls = np.array(data["walls"], dtype=float)
        beacon = np.array(data["beacon"], dtype=float)
        start = tuple(float(v) for v in data["start"])
    except (TypeError, ValueError, OverflowError):
        raise InputError(where, "walls, beacon and start must be lists of numbers") from None
    if not (np.isfinite(walls).all() and np.isfinite(beacon).all()
            and np.isfinite(start).all()):
        raise InputError(where, "walls, beacon and start must be finite numbers")
    if walls.ndim != 2 or walls.shape[1] != 4 or len(walls) < 3:
        raise InputError(where, "walls must be a list of at least 3 segments [x1, y1, x2, y2]")
    if beacon.shape != (4,):
        raise InputError(where, "beacon must be one segment [x1, y1, x2, y2]")
    if len(start) != 3:
        raise InputError(where, "start must be [x, y, heading in degrees]")
    if np.any(np.hypot(walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1]) <= 0):
        raise InputError(where, "a wall segment has zero length")
    ends = np.concatenate([walls[:, :2], walls[:, 2:]])
    for i, (x, y) in enumerate(ends):
        joined = np.sum(np.hypot(ends[:, 0] - x, ends[:, 1] - y) < GEOMETRY_TOLERANCE) - 1
        if joined < 1:
            raise InputError(where, f"open boundary: the wall end ({x:g}, {y:g}) meets no other "
                                    "wall")
    on_wall = [max(_point_segment_distance(beacon[0], beacon[1], w),
                   _point_segment_distance(beacon[2], beacon[3], w)) < GEOMETRY_TOLERANCE
               for w in walls]
    if not any(on_wall):
        raise InputError(where, f"beacon {beacon.tolist()} does not lie along any wall")
    x, y, heading = start
    if not _inside(x, y, walls):
        raise InputError(where, f"start ({x:g}, {y:g}) is outside the enclosure")
    clearance = min(_point_segment_distance(x, y, w) for w in walls)
    if clearance < radius:
        raise InputError(where, f"start ({x:g}, {y:g}) puts the robot (radius {radius:g} m) "
                                f"inside a wall ({clearance:.3f} m from it)")
    return Enclosure(str(data.get("name", where)), walls, beacon,
                     (x, y, math.radians(heading)))


def load_enclosure(name_or_path: str, radius: float) -> Enclosure:
    path = resolve_enclosure_path(name_or_path)
    text = read_text(path, str(path))
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)  # where the parser stopped, if it says
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        why = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise InputError(str(path), f"not valid YAML{at} ({why})") from None
    except RecursionError:
        raise InputError(str(path), "not valid YAML (nested too deeply)") from None
    enclosure = parse_enclosure(data, str(path), radius)
    return Enclosure(Path(name_or_path).stem if path.parent == ENCLOSURES_DIR else str(path),
                     enclosure.walls, enclosure.beacon, enclosure.start)


# ------------------------------------------------------------------------------ simulator
@dataclass(frozen=True)
class RobotSpec:
    """The robot, its drive and its sensors (the values and their reasons are in
    conf/env/robot.yaml's ``robot`` block, whose schema this is)."""

    radius: float = key("m: the body's radius", lo=0, lo_open=True)
    wheelbase: float = key("m", lo=0, lo_open=True)
    max_wheel_speed: float = key("m/s: the motors' clamp", lo=0, lo_open=True)
    mass: float = key("kg", lo=0, lo_open=True)
    dt: float = key("s: the physics step", lo=0, lo_open=True)
    action_seconds: float = key("s per action (a whole number of physics steps)", lo=0,
                                lo_open=True)
    turn_degrees: float = key("degrees a turn action turns", lo=0, lo_open=True)
    range_max: float = key("m: the range sensors' reach from the body's edge", lo=0,
                           lo_open=True)
    camera_half_angle_degrees: float = key("the camera's half field of view", lo=0, hi=180,
                                           lo_open=True)
    camera_range: float = key("m: how far the camera sees the beacon", lo=0, lo_open=True)
    touch_distance: float = key("m: this near the beacon counts as touching it", lo=0,
                                lo_open=True)
    collision_slop: float = key("m: pymunk's allowed overlap", lo=0)

    def wheel_speeds(self, action: int) -> tuple:
        """(left, right) wheel speeds of an action, m/s, within +-max_wheel_speed."""
        turn = math.radians(self.turn_degrees) / self.action_seconds * self.wheelbase / 2
        v = self.max_wheel_speed
        return ((v, v), (-v, -v), (-turn, turn), (turn, -turn))[action]


class Simulator:
    """One robot in one enclosure. ``act(a)`` runs action a for ``action_seconds``."""

    def __init__(self, enclosure: Enclosure, spec: RobotSpec):
        for a in range(4):
            if max(abs(w) for w in spec.wheel_speeds(a)) > spec.max_wheel_speed + 1e-12:
                raise InputError("env.robot.turn_degrees",
                                 "turning that far in one action needs wheel speeds above "
                                 "max_wheel_speed")
        self.enclosure, self.spec = enclosure, spec
        self.space = space = pymunk.Space()
        space.collision_slop = spec.collision_slop   # metres, not pymunk's default 0.1 "pixels"
        space.iterations = 10
        for x1, y1, x2, y2 in enclosure.walls:
            wall = pymunk.Segment(space.static_body, (x1, y1), (x2, y2), 0.0)
            wall.friction, wall.elasticity = 0.3, 0.0
            wall.collision_type = WALL_TYPE
            wall.filter = pymunk.ShapeFilter(categories=WALL_CATEGORY)
            space.add(wall)
        self.beacon = pymunk.Segment(space.static_body, tuple(enclosure.beacon[:2]),
                                     tuple(enclosure.beacon[2:]), 0.0)
        self.beacon.sensor = True
        self.beacon.filter = pymunk.ShapeFilter(categories=0, mask=0)  # seen, never hit
        space.add(self.beacon)
        self.beacon_point = 0.5 * (enclosure.beacon[:2] + enclosure.beacon[2:])
        self.body = pymunk.Body(spec.mass, pymunk.moment_for_circle(spec.mass, 0, spec.radius))
        shape = pymunk.Circle(self.body, spec.radius)
        shape.friction, shape.elasticity = 0.3, 0.0
        shape.collision_type = ROBOT_TYPE
        shape.filter = pymunk.ShapeFilter(categories=ROBOT_CATEGORY)
        self.control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pivot = pymunk.PivotJoint(self.control, self.body, (0, 0), (0, 0))
        pivot.max_bias, pivot.max_force = 0.0, 200.0    # drive force: a few g on 2.5 kg
        gear = pymunk.GearJoint(self.control, self.body, 0.0, 1.0)
        gear.max_bias, gear.max_force = 0.0, 50.0
        space.add(self.body, shape, self.control, pivot, gear)
        self._pushing = False
        self._command = (0.0, 0.0)
        self._substeps = int(round(spec.action_seconds / spec.dt))
        # Touching: within this reach of the beacon segment, so inside its bounding box grown
        # by the reach (and a micrometre, for rounding), which touching_beacon tests first.
        self._touch_reach = spec.radius + spec.touch_distance
        grow = self._touch_reach + 1e-6
        (bx0, bx1), (by0, by1) = (sorted(enclosure.beacon[[0, 2]]),
                                  sorted(enclosure.beacon[[1, 3]]))
        self._touch_box = (bx0 - grow, by0 - grow, bx1 + grow, by1 + grow)
        self._query = ffi.new("cpSegmentQueryInfo *")  # a sensor ray's result, reused
        space.on_collision(ROBOT_TYPE, WALL_TYPE, pre_solve=self._contact)
        self.reset()

    def _contact(self, arbiter, space, data) -> None:
        """A contact is a collision if the commanded motion points into the wall."""
        n = arbiter.normal  # from the robot towards the wall
        if self._command[0] * n.x + self._command[1] * n.y > 1e-9:
            self._pushing = True

    def reset(self) -> None:
        """Put the robot at rest at its start pose."""
        x, y, heading = self.enclosure.start
        self.set_pose(x, y, heading)

    def set_pose(self, x: float, y: float, heading: float) -> None:
        for body in (self.body, self.control):
            body.position, body.angle = (x, y), heading
            body.velocity, body.angular_velocity = (0.0, 0.0), 0.0
        self.space.reindex_shapes_for_body(self.body)

    @property
    def pose(self) -> tuple:
        body_ptr = self.body._body
        p = chipmunk.cpBodyGetPosition(body_ptr)
        return p.x, p.y, chipmunk.cpBodyGetAngle(body_ptr)

    def act(self, action: int) -> tuple:
        """Run one action; returns (collided, touched_beacon). Stops early on a touch."""
        spec = self.spec
        left, right = spec.wheel_speeds(action)
        v, omega = 0.5 * (left + right), (right - left) / spec.wheelbase
        collided = False
        body, control = self.body, self.control
        # The motors reach their speed at once (createsim's model): without this, the drive
        # joints' first step is lost and each action falls 10% short.
        angle = body.angle
        body.velocity = (v * math.cos(angle), v * math.sin(angle))
        body.angular_velocity = omega
        control.angular_velocity = omega  # a kinematic body keeps its velocity: set once
        # The physics steps, the pose and the sensors call Chipmunk through pymunk's own cffi
        # binding: pymunk's Python wrappers (Space.step's bookkeeping for bodies added or
        # removed during a step, which never happens here, the setters' type-checking mixin, a
        # Vec2d per position read, a result object per sensor ray) took a third of a run's
        # time. pymunk is pinned (requirements.lock); test_robot pins the motion, the contacts
        # and the sensors.
        space_ptr, body_ptr, control_ptr = self.space._space, body._body, control._body
        touches = self._touches
        for _ in range(self._substeps):
            angle = chipmunk.cpBodyGetAngle(body_ptr)
            self._command = command = (v * math.cos(angle), v * math.sin(angle))
            chipmunk.cpBodySetVelocity(control_ptr, command)
            self._pushing = False
            chipmunk.cpSpaceStep(space_ptr, spec.dt)
            collided |= self._pushing
            p = chipmunk.cpBodyGetPosition(body_ptr)
            if touches(p.x, p.y):
                return collided, True
        body.velocity, body.angular_velocity = (0.0, 0.0), 0.0  # wheels stop
        return collided, False

    def _touches(self, x: float, y: float) -> bool:
        """The robot at (x, y) touches the beacon (the bounding box first: it is cheaper)."""
        x0, y0, x1, y1 = self._touch_box
        return (x0 <= x <= x1 and y0 <= y <= y1
                and _point_segment_distance(x, y, self.enclosure.beacon) <= self._touch_reach)

    def touching_beacon(self) -> bool:
        x, y, _ = self.pose
        return self._touches(x, y)

    def _wall_hit(self, start, end):
        """The fraction of the way from start to end at which the segment first meets a wall,
        or None if it meets none."""
        hit = chipmunk.cpSpaceSegmentQueryFirst(self.space._space, start, end, 0.0, WALLS_ONLY,
                                                self._query)
        return None if hit == ffi.NULL else self._query.alpha

    def ranges(self) -> list:
        """Distances from the body's edge to the nearest wall at 0, 90, 180, 270 degrees from
        the heading, capped at range_max."""
        x, y, heading = self.pose
        r, reach = self.spec.radius, self.spec.radius + self.spec.range_max
        out = []
        for offset in SENSOR_ANGLES:
            angle = heading + offset
            alpha = self._wall_hit((x, y), (x + reach * math.cos(angle),
                                            y + reach * math.sin(angle)))
            out.append(self.spec.range_max if alpha is None else max(alpha * reach - r, 0.0))
        return out

    def beacon_in_view(self) -> bool:
        """The beacon's centre within +-half angle of the heading, within camera range, and no
        wall between the camera (the robot's centre) and it."""
        x, y, heading = self.pose
        bx, by = self.beacon_point
        dx, dy = bx - x, by - y
        distance = math.hypot(dx, dy)
        if distance > self.spec.camera_range:
            return False
        off = (math.atan2(dy, dx) - heading + math.pi) % (2 * math.pi) - math.pi
        if abs(off) > math.radians(self.spec.camera_half_angle_degrees):
            return False
        # Stop the sight line 1 mm short of the beacon, so the wall it hangs on does not count.
        u = max(0.0, 1.0 - 1e-3 / distance)
        return self._wall_hit((x, y), (x + u * dx, y + u * dy)) is None


# ------------------------------------------------------------------------ discretisation
@dataclass(frozen=True)
class Discretisation:
    """Environment-centric cells (x, y, heading) and agent-centric sensor bins."""

    bounds: tuple
    nx: int = 15
    ny: int = 15
    n_headings: int = 8
    range_bins: tuple = (0.3, 1.0)

    @property
    def n_poses(self) -> int:
        return self.nx * self.ny * self.n_headings

    @property
    def terminal_state(self) -> int:
        """The absorbing 'beacon touched' state, after the pose cells."""
        return self.n_poses

    @property
    def n_states(self) -> int:
        return self.n_poses + 1

    @property
    def n_agent_states(self) -> int:
        return (len(self.range_bins) + 1) ** len(SENSOR_ANGLES) * 2

    def cell(self, x: float, y: float, heading: float) -> tuple:
        x0, y0, x1, y1 = self.bounds
        i = min(max(int((x - x0) / (x1 - x0) * self.nx), 0), self.nx - 1)
        j = min(max(int((y - y0) / (y1 - y0) * self.ny), 0), self.ny - 1)
        k = int(round(heading / (2 * math.pi) * self.n_headings)) % self.n_headings
        return i, j, k

    def state(self, x: float, y: float, heading: float) -> int:
        i, j, k = self.cell(x, y, heading)
        return (i * self.ny + j) * self.n_headings + k

    def agent_state(self, ranges, in_view: bool) -> int:
        d = 0
        n_bins = len(self.range_bins) + 1
        for value in ranges:
            d = d * n_bins + bisect.bisect_right(self.range_bins, value)  # edges sorted (validated)
        return d * 2 + int(in_view)

    def tabular_env(self) -> TabularEnv:
        """The tables Algorithm 1's kernels read: terminal flags and each state's coordinates.

        Transitions happen in the simulator, so next_state/reward are unused (-1/0);
        agent_state[s] is written as the run goes: the d last observed in s (abstract policy).
        """
        n = self.n_states
        i, j, k = np.meshgrid(np.arange(self.nx), np.arange(self.ny), np.arange(self.n_headings),
                              indexing="ij")
        coords = np.zeros((n, 3), np.int64)
        coords[:-1] = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1)
        terminal = np.zeros(n, bool)
        terminal[self.terminal_state] = True
        return TabularEnv(next_state=np.full((n, 4), -1, np.int64), reward=np.zeros((n, 4)),
                          agent_state=np.zeros(n, np.int64), terminal=terminal,
                          start=np.int64(0), coords=coords,
                          dims=np.array([self.nx, self.ny, self.n_headings], np.int64),
                          wrap=np.array([False, False, True]),
                          pair=pairs_of(self.n_agent_states, 4), features=NO_FEATURES)
