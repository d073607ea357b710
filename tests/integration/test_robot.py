"""Robot runs: determinism, Algorithm 1's invariants, prediction accuracy on a scripted
episode, what the predictor learns."""
import math

import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.envs.robot import domain
from predtransfer.envs.robot import env as rb
from predtransfer.run import runner
from predtransfer.run.conditions import conditions
from tests.helpers import make_cfg


@pytest.fixture(scope="module")
def cfg():
    return make_cfg(["figure=fig8"])


def _trajectory(cfg, seed, method="prediction"):
    cond = next(c for c in conditions(cfg) if c["method"] == method)
    cond = {**cond, "train_steps": 300, "steps": 300}
    p = alg.Params(**cond["params"])
    trace = []
    ak, _ = domain.train(cond, p, seed, trace=trace)
    rewards, _, extra = domain.test(cond, ak, p, seed + 1, trace=trace)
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
    cond = next(c for c in conditions(cfg) if c["method"] == "prediction")
    cond = {**cond, "train_steps": 3000, "steps": 1000}
    rewards, summary = runner.run_one(cond, 0)
    assert set(np.unique(rewards)) <= {-0.1, -0.05, 10.0}
    assert summary["predictions_per_step"] > 0
    assert 0 <= summary["prediction_accuracy"] <= 1
    assert summary["backups_per_step"] <= cond["params"]["max_backups"]
    assert summary["training_solves"] >= 1


# ------------------------------------------------------------------- prediction accuracy
def _turning_episode(cfg, left_delta, left_reward, right_delta, right_reward, steps=6):
    """A scripted test episode: Q-learning (epsilon 0) whose Q makes it turn right from the
    start's heading bin 4 (west) to bin 3, then left back to 4, and so on, in place. Every
    agent-centric pair is trusted (T_a = 10 > t_a = 5) and predicts, for a left turn, a heading
    change of ``left_delta`` bins and reward ``left_reward`` (likewise for a right turn). With
    t_e = 1 the predicate fires on the first right turn (from bin 4) and the first left turn
    (from bin 3) only: two predictions, each checked against what the robot then observes."""
    cond = next(c for c in conditions(cfg) if c["method"] == "prediction")
    p = alg.Params(**cond["params"])._replace(learner=alg.Q_LEARNING, epsilon=0.0)
    task = domain.RobotTask(cond["env"], cond["train_map"])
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


@pytest.mark.parametrize("goal", ["absorbing", "restart"])
def test_the_predictor_learns_the_motion_to_the_beacon_or_the_jump_to_the_start(cfg, goal):
    """Absorbing: touching the beacon ends the trial in an absorbing state whose coordinates
    are no pose; the agent-centric system must learn the motion the robot made (at most one
    cell and one heading bin per action), so no learned change exceeds 1 after training that
    touched it. Restart (the paper's "relocated to the start state"): the touch's s' is the
    start pose, so the pairs that touched the beacon learn a jump of several cells (the
    training beacon is 10 cells west of the start) and no other pair does."""
    cond = next(c for c in conditions(cfg) if c["method"] == "prediction")
    cond = {**cond, "train_steps": 20000}
    cond["env"] = {**cond["env"], "training_solves": 2, "goal": goal}
    ak, info = domain.train(cond, alg.Params(**cond["params"]), 5)
    assert info["training_solves"] == 2
    touched = ak.r_hat > 0.0  # only a touch pays more than nothing
    if goal == "absorbing":
        assert np.abs(ak.delta).max() <= 1.0 + 1e-12
    else:
        assert touched.any() and np.abs(ak.delta[touched]).max() > 2.0
        assert np.abs(ak.delta[~touched]).max() <= 1.0 + 1e-12
    assert ak.T_a.sum() == info["training_actions"]
