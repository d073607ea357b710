"""The simulated robot (Section III-B): physics, sensors, discretisation and enclosures,
against hand-computed values and arbitrary input."""
import dataclasses
import math
import random
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from predtransfer.core import algorithm as alg
from predtransfer.envs.robot import domain
from predtransfer.envs.robot import env as rb
from predtransfer.envs.robot import env as robot
from predtransfer.errors import InputError
from predtransfer.learners import predictor
from predtransfer.run.config import validate
from tests.helpers import make_cfg

SPEC = domain.spec_of(make_cfg(["figure=fig8"]).env)  # conf/env/robot.yaml's robot
R = SPEC.radius


def sim_in(name="train", **spec):
    spec = dataclasses.replace(SPEC, **spec)
    return rb.Simulator(rb.load_enclosure(name, spec.radius), spec)


@pytest.fixture(scope="module")
def cfg():
    return make_cfg(["figure=fig8"])


def test_random_driving_never_leaves_the_enclosure():
    sim = sim_in()
    enc = sim.enclosure
    rng = random.Random(7)
    touches = collisions = 0
    for _ in range(5000):
        collided, touched = sim.act(rng.randrange(4))
        collisions += collided
        x, y, _ = sim.pose
        assert rb._inside(x, y, enc.walls)
        clearance = min(rb._point_segment_distance(x, y, w) for w in enc.walls)
        # contacts are found after a step's move and pushed out over the next steps: the disc
        # may overlap a wall a little (conf/env/robot.yaml: dt), never by a centimetre
        assert clearance >= R - 0.01, (x, y, clearance)
        if touched:
            touches += 1
            sim.reset()
    assert collisions > 100  # the walls were hit, often: the test is not vacuous


def test_touching_is_within_radius_plus_touch_distance_of_the_beacon_segment():
    """The beacon [0, 0.85, 0, 1.15] lies on x = 0: the distance from (x, y) is x beside it and
    the distance to the nearer end beyond it, derived here by hand, not with the simulator's
    helper. Poses all round the segment, and just inside and outside the reach."""
    sim = sim_in()
    reach = SPEC.radius + SPEC.touch_distance

    def by_hand(x, y):
        dy = 0.0 if 0.85 <= y <= 1.15 else min(abs(y - 0.85), abs(y - 1.15))
        return math.sqrt(x * x + dy * dy) <= reach

    poses = [(reach - 1e-9, 1.0), (reach + 1e-9, 1.0), (0.05, 0.85 - 0.17), (0.05, 1.3),
             (0.12, 1.15 + 0.13), (0.12, 1.15 + 0.14), (0.3, 1.0), (1.0, 3.0)]
    rng = random.Random(3)
    poses += [(rng.uniform(0.0, 0.4), rng.uniform(0.4, 1.6)) for _ in range(2000)]
    touching = []
    for x, y in poses:
        sim.body.position = (x, y)
        touching.append(sim.touching_beacon())
        assert touching[-1] == by_hand(x, y), (x, y)
    assert 100 < sum(touching) < len(poses) - 100  # both answers were tested often


def test_driving_into_a_wall_is_a_collision_costing_its_reward(cfg):
    task = domain.RobotTask(cfg.env, "train")
    task.sim.set_pose(0.5, 2.5, math.pi)  # facing the west wall, 0.33 m of room
    rewards = [task.step(rb.FORWARD)[2] for _ in range(3)]
    assert rewards == [-0.05, -0.1, -0.1]
    assert task.sim.pose[0] == pytest.approx(R, abs=2 * SPEC.collision_slop)
    assert task.step(rb.LEFT)[2] == -0.05       # turning in place against the wall: no push
    task.sim.set_pose(R, 2.5, math.pi)
    assert task.step(rb.BACKWARD)[2] == -0.05   # backing away from it is no collision


def test_actions_move_about_one_cell_or_one_heading_bin():
    sim = sim_in()
    sim.set_pose(1.0, 1.0, 0.0)
    sim.act(rb.FORWARD)
    assert sim.pose[0] - 1.0 == pytest.approx(0.25, abs=1e-6)
    sim.act(rb.LEFT)
    assert sim.pose[2] == pytest.approx(math.pi / 4, abs=1e-6)
    sim.act(rb.RIGHT)
    sim.act(rb.RIGHT)
    assert sim.pose[2] == pytest.approx(-math.pi / 4, abs=1e-6)


@pytest.mark.parametrize("pose, expected", [
    # (x, y, heading in degrees): ranges at 0, 90, 180, 270 degrees from the heading, from the
    # body's edge, computed by hand in the L (walls x=0, x=4 below y=2, y=0, y=4 left of x=2)
    ((1.0, 1.0, 0), [3 - R, 3 - R, 1 - R, 1 - R]),
    ((3.0, 1.5, 90), [0.5 - R, 3 - R, 1.5 - R, 1 - R]),
    ((0.5, 1.0, 45), [1.5 * math.sqrt(2) - R, 0.5 * math.sqrt(2) - R,
                      0.5 * math.sqrt(2) - R, 1.0 * math.sqrt(2) - R]),
    ((0.5, 0.5, 0), [3.0, 3.0, 0.5 - R, 0.5 - R]),   # 3.5 m to the east and north: capped at 3
])
def test_range_sensors_match_hand_computed_distances(pose, expected):
    sim = sim_in()
    x, y, heading = pose
    sim.set_pose(x, y, math.radians(heading))
    assert sim.ranges() == pytest.approx(expected, abs=1e-9)


def test_camera_sees_the_beacon_when_facing_it_and_not_through_a_wall():
    sim = sim_in("train")              # beacon on the west wall at (0, 1)
    sim.set_pose(3.5, 1.0, math.pi)
    assert sim.beacon_in_view()
    sim.set_pose(3.5, 1.0, math.pi + math.radians(70))  # beyond the +-60 degree field of view
    assert not sim.beacon_in_view()
    sim.set_pose(3.5, 1.0, 0.0)        # facing away
    assert not sim.beacon_in_view()
    sim = sim_in("test")               # beacon on the north wall at (1, 4), round the corner
    sim.set_pose(3.5, 1.0, math.atan2(3.0, -2.5))     # facing it, the corner in between
    assert not sim.beacon_in_view()
    sim.set_pose(1.0, 1.0, math.pi / 2)
    assert sim.beacon_in_view()
    sim = sim_in("test", camera_range=2.0)             # 3 m away: out of range
    sim.set_pose(1.0, 1.0, math.pi / 2)
    assert not sim.beacon_in_view()


def test_discretisation_covers_the_state_spaces():
    disc = rb.Discretisation((0.0, 0.0, 4.0, 4.0))
    assert disc.n_states == 15 * 15 * 8 + 1 and disc.n_agent_states == 162
    assert disc.state(0.0, 0.0, 0.0) == 0
    assert disc.state(4.0, 4.0, -math.pi / 4) == (14 * 15 + 14) * 8 + 7
    assert disc.cell(1.0, 3.0, math.radians(100)) == (3, 11, 2)
    assert disc.agent_state([0.1, 0.5, 2.0, 3.0], True) == ((0 * 3 + 1) * 3 + 2) * 3 * 2 + 2 * 2 + 1
    env = disc.tabular_env()
    assert env.terminal.sum() == 1 and env.terminal[disc.terminal_state]
    assert (env.coords[:-1].max(axis=0) == [14, 14, 7]).all()


ENCLOSURE = yaml.safe_load((rb.ENCLOSURES_DIR / "train.yaml").read_text())


BAD_ENCLOSURES = {
    "open boundary": ({**ENCLOSURE, "walls": ENCLOSURE["walls"][:-1]}, "open boundary"),
    "beacon off the walls": ({**ENCLOSURE, "beacon": [1, 1, 1, 1.3]}, "does not lie along"),
    "start in a wall": ({**ENCLOSURE, "start": [0.1, 1.0, 0]}, "inside a wall"),
    "start outside": ({**ENCLOSURE, "start": [3.0, 3.0, 0]}, "outside the enclosure"),
    "not a mapping": ([1, 2, 3], "must be a mapping"),
}


@pytest.mark.parametrize("name", BAD_ENCLOSURES)
def test_bad_enclosures_are_named_with_their_problem(tmp_path, name):
    data, problem = BAD_ENCLOSURES[name]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(InputError, match=problem) as err:
        validate(make_cfg(["figure=fig8", f"env.test_map={path}"]))
    assert "env.test_map" in str(err.value) and str(path) in str(err.value)


def test_an_enclosure_that_is_not_yaml_says_where_the_parser_stopped(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("walls: [[0, 0], [1\nbeacon: {x: 1\n")  # the list runs into line 2
    with pytest.raises(InputError, match=r"not valid YAML at line 2, column 7 \(expected ','"):
        validate(make_cfg(["figure=fig8", f"env.test_map={path}"]))


def test_within_one_cell_is_each_variable_within_one_bin_headings_round(cfg):
    """Index (x * 15 + y) * 8 + heading. (3, 4, 7) and (4, 5, 0): each within one (heading 7
    to 0 is one bin round); (3, 4, 7) and (5, 4, 7): x two apart; (3, 4, 2) and (3, 4, 6):
    four headings apart."""
    task = domain.RobotTask(cfg.env, "train")

    def s(x, y, h):
        return (x * 15 + y) * 8 + h
    assert task._near(s(3, 4, 7), s(4, 5, 0)) and task._near(s(3, 4, 7), s(3, 4, 7))
    assert not task._near(s(3, 4, 7), s(5, 4, 7))
    assert not task._near(s(3, 4, 2), s(3, 4, 6))


def test_predictions_are_clipped_to_the_space_and_wrap_round_headings():
    """The robot's state space (15 x 15 cells, 8 headings; index (x * 15 + y) * 8 + heading).
    From the corner cell (0, 14) facing bin 7, a predicted change of (-2, +3, +2) clips x to 0
    and y to 14 and wraps the heading to 1: state (0 * 15 + 14) * 8 + 1 = 113. A change of
    (+3, -3, -9) from (13, 1, 0) gives (14, 0, 7): (14 * 15 + 0) * 8 + 7 = 1687."""
    env = robot.Discretisation((0.0, 0.0, 4.0, 4.0)).tabular_env()
    ak = alg.new_agent_knowledge(env.pair.size, 3, 0.0)
    d, a = 5, 2
    for start, change, expected in (((0, 14, 7), (-2, 3, 2), 113),
                                    ((13, 1, 0), (3, -3, -9), 1687)):
        s = (start[0] * 15 + start[1]) * 8 + start[2]
        ak.delta[env.pair[d, a]] = change
        ak.r_hat[env.pair[d, a]] = -0.5
        assert predictor.predict(env, ak, s, d, a, False) == (expected, -0.5)


# derandomize: the same 300 examples on every run, so CI cannot fail by chance (a bug found
# is then found every time); no example database left in the checkout.
FUZZ = settings(max_examples=300, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow])


def _load_bytes(data: bytes, suffix, load):
    """load(path) of a file holding ``data``: a valid result, or one InputError naming it."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"fuzz{suffix}"
        path.write_bytes(data)
        try:
            return load(str(path))
        except InputError as e:
            assert str(path) in str(e) and "\n" not in str(e)
            return None


NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10 ** 400),
                    st.booleans(), st.none(), st.text(max_size=3))


STRUCTURES = st.recursive(NUMBERS, lambda inner: st.lists(inner, max_size=6) | st.dictionaries(
    st.sampled_from(["walls", "beacon", "start", "name"]), inner, max_size=4), max_leaves=30)


@FUZZ
@given(st.one_of(st.binary(max_size=200), STRUCTURES.map(lambda d: yaml.safe_dump(d).encode())))
def test_any_bytes_give_a_valid_enclosure_or_one_line(data):
    enc = _load_bytes(data, ".yaml", lambda p: robot.load_enclosure(p, 0.17))
    if enc is not None:
        assert enc.walls.shape[1] == 4 and robot._inside(enc.start[0], enc.start[1], enc.walls)
