"""The simulated robot (Section III-B): physics, sensors, discretisation, determinism, input."""
import math
import random
import subprocess
import sys

import numpy as np
import pytest
import yaml

from predtransfer import algorithm as alg
from predtransfer import experiment
from predtransfer.domains import robot as dom
from predtransfer.envs import robot as rb
from predtransfer.errors import InputError

from conftest import make_cfg

SPEC = rb.RobotSpec()
R = SPEC.radius


def sim_in(name="train", **spec):
    spec = rb.RobotSpec(**spec)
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
    task = dom.RobotTask(cfg.env, "train")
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


def _trajectory(cfg, seed, method="prediction"):
    cond = next(c for c in experiment.conditions(cfg) if c["method"] == method)
    cond = {**cond, "train_steps": 300, "steps": 300}
    p = alg.Params(**cond["params"])
    trace = []
    ak, _ = dom.train(cond, p, seed, trace=trace)
    rewards, _, extra = dom.test(cond, ak, p, seed + 1, trace=trace)
    return trace, rewards


def test_the_same_seed_gives_the_same_trajectory(cfg):
    a, ra = _trajectory(cfg, 3)
    b, rb_ = _trajectory(cfg, 3)
    c, _ = _trajectory(cfg, 4)
    assert a == b and np.array_equal(ra, rb_)
    assert a != c


def test_a_robot_run_keeps_algorithm_1s_invariants(cfg):
    """Prediction in the robot: the predicate fires, predictions are measured, the learner does
    at most max_backups backups per real step, and every step is one of the three rewards."""
    cond = next(c for c in experiment.conditions(cfg) if c["method"] == "prediction")
    cond = {**cond, "train_steps": 3000, "steps": 1000}
    rewards, summary = experiment.run_one(cond, 0)
    assert set(np.unique(rewards)) <= {-0.1, -0.05, 10.0}
    assert summary["predictions_per_step"] > 0
    assert 0 <= summary["prediction_accuracy"] <= 1
    assert summary["backups_per_step"] <= cond["params"]["max_backups"]
    assert summary["training_solves"] >= 1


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
        experiment.validate(make_cfg(["figure=fig8", f"env.test_map={path}"]))
    assert "env.test_map" in str(err.value) and str(path) in str(err.value)


def test_cli_bad_enclosure_is_one_line_before_any_run(tmp_path):
    path = tmp_path / "open.yaml"
    path.write_text(yaml.safe_dump(BAD_ENCLOSURES["open boundary"][0]))
    proc = subprocess.run([sys.executable, "-m", "predtransfer", "figure=fig8",
                           f"env.train_map={path}", f"run.results_dir={tmp_path / 'r'}"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "open boundary" in lines[0] and "Traceback" not in proc.stderr
    assert not (tmp_path / "r").exists()


# ------------------------------------------------------------------- prediction accuracy
def _turning_episode(cfg, left_delta, left_reward, right_delta, right_reward, steps=6):
    """A scripted test episode: Q-learning (epsilon 0) whose Q makes it turn right from the
    start's heading bin 4 (west) to bin 3, then left back to 4, and so on, in place. Every
    agent-centric pair is trusted (T_a = 10 > t_a = 5) and predicts, for a left turn, a heading
    change of ``left_delta`` bins and reward ``left_reward`` (likewise for a right turn). With
    t_e = 1 the predicate fires on the first right turn (from bin 4) and the first left turn
    (from bin 3) only: two predictions, each checked against what the robot then observes."""
    cond = next(c for c in experiment.conditions(cfg) if c["method"] == "prediction")
    p = alg.Params(**cond["params"])._replace(learner=alg.Q_LEARNING, epsilon=0.0)
    task = dom.RobotTask(cond["env"], cond["train_map"])
    ek = task.new_env_knowledge(cond, alg.Q_LEARNING)
    x, y, heading = task.enclosure.start
    west = task.disc.state(x, y, heading)
    north_west = task.disc.state(x, y, heading - math.pi / 4)
    assert task.disc.cell(x, y, heading)[2] == 4 and task.disc.cell(x, y, heading - math.pi / 4)[2] == 3
    ek.Q[:] = 0.0
    ek.Q[west, rb.RIGHT] = ek.Q[north_west, rb.LEFT] = 100.0
    ak = alg.new_agent_knowledge(task.env.pair.size, 3, 0.0)
    ak.T_a[:] = 10
    per_action = ak.delta.reshape(-1, 4, 3)
    per_action[:, rb.LEFT] = (0, 0, left_delta)
    per_action[:, rb.RIGHT] = (0, 0, right_delta)
    ak.r_hat.reshape(-1, 4)[:, rb.LEFT] = left_reward
    ak.r_hat.reshape(-1, 4)[:, rb.RIGHT] = right_reward
    _, _, _, accuracy = task.run(ek, ak, p, steps, seed=0)
    assert ek.T_e[west, rb.RIGHT] == steps // 2 and ek.T_e[north_west, rb.LEFT] == steps // 2
    return accuracy


STEP = -0.05  # conf/env/robot.yaml: the reward of a turn in place
TOLERANCE = 0.025


@pytest.mark.parametrize("left, right, expected", [
    ((+1, STEP), (-1, STEP), 1.0),                      # both right
    ((+1, STEP), (+1, STEP), 0.5),                      # the right turn's heading is wrong
    ((+1, STEP + 2 * TOLERANCE), (-1, STEP), 0.5),      # the left turn's reward is off
    ((+1, STEP + 0.9 * TOLERANCE), (-1, STEP), 1.0),    # ... but within the tolerance
    ((0, STEP), (0, STEP - 0.1), 0.0),                  # both wrong
])
def test_prediction_accuracy_counts_right_and_wrong_predictions(cfg, left, right, expected):
    accuracy = _turning_episode(cfg, *left, *right)
    assert accuracy["prediction_accuracy"] == expected  # the predictions used
    # every step is trusted (T_a > t_a), so the other definitions count all six
    assert all(0.0 <= accuracy[k] <= 1.0 for k in ("accuracy_trusted", "accuracy_trusted_pose",
                                                   "accuracy_trusted_near"))
    assert accuracy["accuracy_trusted_pose"] >= accuracy["accuracy_trusted"]
    assert accuracy["accuracy_trusted_near"] >= accuracy["accuracy_trusted_pose"]


def test_within_one_cell_is_each_variable_within_one_bin_headings_round(cfg):
    """Index (x * 15 + y) * 8 + heading. (3, 4, 7) and (4, 5, 0): each within one (heading 7
    to 0 is one bin round); (3, 4, 7) and (5, 4, 7): x two apart; (3, 4, 2) and (3, 4, 6):
    four headings apart."""
    task = dom.RobotTask(cfg.env, "train")

    def s(x, y, h):
        return (x * 15 + y) * 8 + h
    assert task._near(s(3, 4, 7), s(4, 5, 0)) and task._near(s(3, 4, 7), s(3, 4, 7))
    assert not task._near(s(3, 4, 7), s(5, 4, 7))
    assert not task._near(s(3, 4, 2), s(3, 4, 6))


@pytest.mark.parametrize("goal", ["absorbing", "restart"])
def test_the_predictor_learns_the_motion_to_the_beacon_or_the_jump_to_the_start(cfg, goal):
    """Absorbing: touching the beacon ends the trial in an absorbing state whose coordinates
    are no pose; the agent-centric system must learn the motion the robot made (at most one
    cell and one heading bin per action), so no learned change exceeds 1 after training that
    touched it. Restart (the paper's "relocated to the start state"): the touch's s' is the
    start pose, so the pairs that touched the beacon learn a jump of several cells (the
    training beacon is 10 cells west of the start) and no other pair does."""
    cond = next(c for c in experiment.conditions(cfg) if c["method"] == "prediction")
    cond = {**cond, "train_steps": 20000}
    cond["env"] = {**cond["env"], "training_solves": 2, "goal": goal}
    ak, info = dom.train(cond, alg.Params(**cond["params"]), 5)
    assert info["training_solves"] == 2
    touched = ak.r_hat > 0.0  # only a touch pays more than nothing
    if goal == "absorbing":
        assert np.abs(ak.delta).max() <= 1.0 + 1e-12
    else:
        assert touched.any() and np.abs(ak.delta[touched]).max() > 2.0
        assert np.abs(ak.delta[~touched]).max() <= 1.0 + 1e-12
    assert ak.T_a.sum() == info["training_actions"]
