"""The kernels against the plain-Python reference agent (tests/reference_agent.py), bit for bit.

Every learner, method, predicate reading and predictor: a training task, then a test task on
another map with agent-centric knowledge kept, both long enough that Q-learning's T_e crosses
its threshold of 1000 (so the novel predicate stops firing and the literal one starts). Rewards,
Q, the agent-centric knowledge and the work counters must all be equal.
"""
import numpy as np
import pytest

from predtransfer.core import algorithm as alg
from predtransfer.core.predicates import AUTHORS_CODE, CONFIDENT, KWIK, LITERAL, NOVEL
from predtransfer.envs.grid import env as grid
from predtransfer.envs.tabular import TabularEnv, stochastic_tables
from predtransfer.learners import LEARNERS
from tests.helpers import CONTROL_LEARNERS, FIGURE_LEARNERS, PAPER_LEARNERS, REWARDS, params
from tests.reference_agent import ReferenceAgent

TRAIN = """\
########
#S..~..#
#.##~#.#
#....~G#
########
"""
TEST = """\
#######
#S.~..#
#.#~#.#
#.....#
#.~#.G#
#######
"""
TRAIN_STEPS, TEST_STEPS = 6000, 20000

# Fig. 6's random predictions as conf/method/default.yaml sets them (a prediction condition's
# Params hold neutral values there: it never reads them)
NOISE = {"oracle": True, "error_low": -1, "error_high": 1, "error_r_low": -1.0,
         "error_r_high": 0.0}
CASES = {
    "no_transfer": ("no_transfer", {}),
    "no_transfer_first_ties": ("no_transfer", {"random_ties": False}),
    "shared_features": ("shared_features", {}),
    "shared_features_visits_3": ("shared_features", {"sf_visits": 3}),
    # its values set as the agent arrives in a novel state, before the update into it
    "shared_features_on_arrival": ("shared_features", {"sf_on_arrival": True}),
    "shared_features_on_arrival_visits_3": ("shared_features", {"sf_on_arrival": True,
                                                                "sf_visits": 3}),
    "abstract_policy": ("abstract_policy", {"tau": 3000.0}),
    "prediction_novel": ("prediction", {"predicate": NOVEL}),
    "prediction_literal": ("prediction", {"predicate": LITERAL}),
    "prediction_authors_code": ("prediction", {"predicate": AUTHORS_CODE}),
    # ... counted as their code counts (variant=authors_code), its predictor rounding s + change
    "prediction_authors_counts": ("prediction", {"predicate": AUTHORS_CODE, "sample_mean": True,
                                                 "quiet_from_agent": True,
                                                 "count_arrivals": True,
                                                 "round_position": True}),
    "prediction_confident": ("prediction", {"predicate": CONFIDENT, "conf_delta": 0.05,
                                            "val_epsilon": 0.05}),
    "noisy_prediction_confident": ("prediction", {**NOISE, "error_rate": 0.1,
                                                  "predicate": CONFIDENT, "conf_delta": 0.05,
                                                  "val_epsilon": 0.05}),
    # the confident predicate study's second noise model: 20% of recorded consequences random
    "sensing_errors_confident": ("prediction", {**NOISE, "oracle": False, "sensing_error": 0.2,
                                                "predicate": CONFIDENT, "conf_delta": 0.05,
                                                "val_epsilon": 0.05}),
    # the kwik known-ness: a deterministic world's pairs known after n_known outcomes; with
    # sensing errors, contradicted pairs known by the exact bound; with Fig. 6's query errors,
    # its validation by the exact test (val_epsilon unread: an absurd one must not matter)
    "prediction_kwik": ("prediction", {"predicate": CONFIDENT, "knownness": KWIK,
                                       "n_known": 1, "conf_delta": 0.05}),
    "sensing_errors_kwik": ("prediction", {**NOISE, "oracle": False, "sensing_error": 0.2,
                                           "predicate": CONFIDENT, "knownness": KWIK,
                                           "n_known": 2, "conf_delta": 0.05}),
    "noisy_prediction_kwik": ("prediction", {**NOISE, "error_rate": 0.1, "predicate": CONFIDENT,
                                             "knownness": KWIK, "n_known": 1,
                                             "conf_delta": 0.05, "val_epsilon": 0.99}),
    "prediction_sample_mean": ("prediction", {"sample_mean": True}),
    "prediction_t_a_50": ("prediction", {"t_a": 50}),
    "noisy_prediction": ("prediction", {**NOISE, "error_rate": 0.1}),
    "noisy_prediction_authors_box": ("prediction", {**NOISE, "error_rate": 0.1,
                                                    "error_high": 0, "error_r_low": -0.1}),
    # the model-based options (Q-learning ignores them: its cases are the plain ones again)
    "prediction_latest_model": ("prediction", {"model_latest": True}),
    "prediction_backup_only": ("prediction", {"predicted_sweep": False}),
    "noisy_prediction_latest_backup": ("prediction", {**NOISE, "error_rate": 0.1,
                                                      "model_latest": True,
                                                      "predicted_sweep": False}),
    "prediction_probability_weight": ("prediction", {"ps_weight": 0}),
    # the sweep's cap counted in Q values, small enough to bind
    "prediction_cap_values": ("prediction", {"cap_values": True, "max_backups": 6}),
    # how predicted transitions stay in the counts model (method.prediction.predicted_counts,
    # retract), alone, together, with wrong predictions and under the latest model
    "prediction_counted_once": ("prediction", {"predicted_once": True}),
    "prediction_retracted": ("prediction", {"retract_predicted": True}),
    "noisy_prediction_once_retracted": ("prediction", {**NOISE, "error_rate": 0.1,
                                                       "predicted_once": True,
                                                       "retract_predicted": True}),
    "prediction_once_retracted_latest": ("prediction", {"predicted_once": True,
                                                        "retract_predicted": True,
                                                        "model_latest": True}),
    # prediction as a prior (method.prediction.prior=pseudo_counts: t_e 1), from the outcome
    # counts, with sensing errors (rewards of rare outcomes the median must pass over), from
    # Fig. 6's noisy perfect predictor (one outcome), and under the latest model, retracted at
    # the first real try and backed up alone
    "prediction_prior": ("prediction", {"prior": True, "prior_kappa": 0.1, "t_e": 1}),
    "sensing_errors_prior": ("prediction", {**NOISE, "oracle": False, "sensing_error": 0.2,
                                            "prior": True, "prior_kappa": 0.1, "t_e": 1}),
    "noisy_prediction_prior": ("prediction", {**NOISE, "error_rate": 0.1, "prior": True,
                                              "prior_kappa": 0.5, "t_e": 1}),
    "prediction_prior_latest_retracted": ("prediction", {"prior": True, "prior_kappa": 0.1,
                                                         "t_e": 1, "model_latest": True,
                                                         "retract_predicted": True,
                                                         "predicted_sweep": False}),
    # the goal as an absorbing cell rather than a jump back to the start
    "no_transfer_absorbing_goal": ("no_transfer", {"goal": "absorbing"}),
    "prediction_absorbing_goal": ("prediction", {"goal": "absorbing"}),
    "shared_features_absorbing_goal": ("shared_features", {"goal": "absorbing"}),
}
AGENT_FIELDS = ("T_a", "delta", "r_hat", "Q_agent", "abstract_greedy")


def _outcome_table(ak, i):
    """The kernel's outcome slots of pair i as the reference agent keeps them."""
    return {tuple(ak.out_change[i, k]): [int(ak.out_count[i, k]), float(ak.out_rsum[i, k])]
            for k in range(ak.out_n[i])}


@pytest.fixture(scope="module")
def maps():
    return {goal: tuple(grid.compile_grid(grid.parse_map(text, name), REWARDS, goal)
                        for text, name in ((TRAIN, "train"), (TEST, "test")))
            for goal in grid.GOAL_TRANSITIONS}


def _both(maps, learner, case, steps=(TRAIN_STEPS, TEST_STEPS), **extra):
    method, kw = CASES[case]
    kw = dict(kw)
    goal = kw.pop("goal", "restart")
    p = params(learner, method, **{**kw, **extra})
    p_train = p._replace(oracle=False, error_rate=0.0)   # Fig. 6 trains as prediction does
    train_env, test_env = maps[goal]
    n_pairs = train_env.pair.size
    ak = alg.new_agent_knowledge(n_pairs, 2, 10.0)
    ref = ReferenceAgent(p_train, n_pairs, 2)
    out = {}
    for name, env, q, n, seed in (("train", train_env, p_train, steps[0], 11),
                                  ("test", test_env, p, steps[1], 12)):
        ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, q.learner)
        rewards, counters = alg.run_task(env, ek, ak, q, n, seed)
        ref.p = q
        ref_rewards = ref.run_task(env, n, seed)
        out[name] = (rewards, ek, counters, np.array(ref_rewards), ref)
    return p, ak, ref, out


def _assert_same(ak, ref, out):
    """Both tasks' trajectories, the test's Q and work counters, and the agent-centric
    knowledge kept across them, equal; returns the test's (rewards, ek, counters)."""
    for name, (rewards, ek, counters, ref_rewards, _) in out.items():
        assert np.array_equal(rewards, ref_rewards), f"{name}: trajectories differ"
    rewards, ek, counters, _, _ = out["test"]
    assert np.array_equal(ek.Q, np.array(ref.Q))
    assert counters.tolist() == ref.counters
    for field in AGENT_FIELDS:
        assert np.array_equal(getattr(ak, field), np.array(getattr(ref, field))), field
    return rewards, ek, counters


def _reaches_the_learner(learner, case):
    """Whether a case is one of ``learner``'s: every case is the paper's learners'; another
    learner's are those that reach its face in a way of their own: not a case that only sets
    options of other learners (the plain case again), nor one whose predictions are noisy
    (the noise is the predictor's part: it reaches a learner as the prediction it hands on,
    as a noise-free case's does)."""
    if learner in PAPER_LEARNERS:
        return True
    kw = CASES[case][1]
    others = {k for m in LEARNERS.values() for k in m.PARAMS} - set(LEARNERS[learner].PARAMS)
    return not (kw and set(kw) <= others) and not (kw.get("oracle") or kw.get("sensing_error"))


LEARNER_CASES = [(learner, case) for learner in FIGURE_LEARNERS for case in CASES
                 if _reaches_the_learner(learner, case)]


@pytest.mark.parametrize("learner, case", LEARNER_CASES)
def test_kernel_equals_the_reference_agent(maps, learner, case):
    p, ak, ref, out = _both(maps, learner, case)
    rewards, ek, counters = _assert_same(ak, ref, out)
    assert ak.steps[0] == ref.steps == TRAIN_STEPS + TEST_STEPS  # kept across the tasks
    if p.method == alg.PREDICTION:
        for i in range(len(ref.outcomes)):
            assert _outcome_table(ak, i) == ref.outcomes[i], i
        assert ak.val_n.tolist() == ref.val_n and ak.val_err.tolist() == ref.val_err
        assert ak.contradictions.tolist() == ref.contradictions
        assert ak.distrusted.tolist() == [int(x) for x in ref.distrusted]
    if case == "sensing_errors_kwik":  # what the kwik cases name happened
        assert sum(ref.contradictions) > 0
    if case == "noisy_prediction_kwik" and learner == "q_learning":  # (many checks a pair)
        assert 0 < sum(ref.distrusted) < sum(e > 0 for e in ref.val_err)  # some erring trusted
    assert ek.T_e.max() > p.t_e  # the threshold t_e (1000 for Q-learning) was crossed
    if p.method == alg.PREDICTION or case.startswith("shared"):
        assert counters[alg.AGENT_TRAINING] == TEST_STEPS
    if case.startswith(("prediction", "sensing")) or case == "noisy_prediction":
        assert counters[alg.PREDICTIONS] > 0  # the predicate fired: not vacuous


# The Dyna controls (Dyna-Q, Dyna-SARSA, ...) without transfer, with predicted transitions and
# with the confident predicate's retraction, and with a planning budget of its own (each
# kernel compiles afresh: the cases are few)
DYNA_CASES = ("no_transfer", "prediction_novel", "prediction_confident")


@pytest.mark.parametrize("learner", CONTROL_LEARNERS)
@pytest.mark.parametrize("case, planning", [*((c, 0) for c in DYNA_CASES), ("no_transfer", 3)])
def test_dyna_equals_the_reference_agent(maps, learner, case, planning):
    """Bit for bit, and its planning budget spent: |A| = 4 updates (or the 3 asked) after each
    real update, so 1 + 4 value updates a step without transfer, as prediction's at most."""
    p, ak, ref, out = _both(maps, learner, case, planning_steps=planning)
    for name, (rewards, ek, counters, ref_rewards, _) in out.items():
        assert np.array_equal(rewards, ref_rewards), f"{name}: trajectories differ"
    rewards, ek, counters, _, _ = out["test"]
    assert np.array_equal(ek.Q, np.array(ref.Q))
    assert counters.tolist() == ref.counters
    # (an on-policy learner's last transition waits for good for its next action: no map here
    # has a terminal state)
    assert counters[alg.BACKUPS] == (planning or 4) * (TEST_STEPS - LEARNERS[learner].ON_POLICY)
    assert ek.dyna_n[0] == len(ref.tried) == ek.dyna_tried.sum()


def test_the_matched_sweep_budget_equals_the_reference_agent(maps):
    """The model-based learner's compute-matched control (no transfer that spends at least
    matched_backups backups a step: its account, learners/model_based.py: spend_matched),
    bit for bit, on a sweep budget of 2 backups and a matched budget of 3.5 a step: more
    backups than the same learner without it, and over the test at least 3.5 a step (the
    account ends below one backup)."""
    _, _, ref, out = _both(maps, "model_based", "no_transfer", matched_backups=3.5,
                           max_backups=2)
    for name, (rewards, ek, counters, ref_rewards, _) in out.items():
        assert np.array_equal(rewards, ref_rewards), f"{name}: trajectories differ"
    rewards, ek, counters, _, _ = out["test"]
    assert np.array_equal(ek.Q, np.array(ref.Q)) and counters.tolist() == ref.counters
    plain = _both(maps, "model_based", "no_transfer", max_backups=2)[3]["test"][2]
    assert plain[alg.BACKUPS] < counters[alg.BACKUPS]
    assert counters[alg.BACKUPS] > 3.5 * TEST_STEPS - 1
    assert ek.mb_n_states[0] == len(ref.tried_states) > 1


def test_the_cases_exercise_what_they_name(maps):
    """The readings differ where they should: literal predictions only once T_e > t_e,
    abstract policy and shared features leave agent-centric traces."""
    _, _, ref, out = _both(maps, "q_learning", "prediction_literal")
    _, _, ref_novel, out_novel = _both(maps, "q_learning", "prediction_novel")
    assert out["test"][2][alg.PREDICTIONS] != out_novel["test"][2][alg.PREDICTIONS]
    _, ak, _, _ = _both(maps, "q_learning", "abstract_policy")
    assert ak.abstract_greedy.sum() > 0


def test_the_predicted_count_options_change_the_model_based_run(maps):
    """Counted once, or retracted at the first real try, the predictions weigh less in the
    model than the paper's one count per visit: each option changes the test run's Q."""
    paper = _both(maps, "model_based", "prediction_novel")[3]["test"][1].Q
    for case in ("prediction_counted_once", "prediction_retracted"):
        assert not np.array_equal(_both(maps, "model_based", case)[3]["test"][1].Q, paper), case


def test_the_two_open_choices_change_the_runs(maps):
    """Shared features set on arrival is not the same run as set on departure (for both
    learners), and a sweep cap of 6 counted in Q values is not the run of 6 popped states (the
    cap binds: a popped state has up to 4 tried actions; test_sweeping.py counts one sweep)."""
    for learner in ("q_learning", "model_based"):
        departure = _both(maps, learner, "shared_features")[3]["test"]
        arrival = _both(maps, learner, "shared_features_on_arrival")[3]["test"]
        assert not np.array_equal(departure[1].Q, arrival[1].Q), learner
    values = _both(maps, "model_based", "prediction_cap_values")[3]["test"]
    states = _both(maps, "model_based", "prediction_novel", max_backups=6)[3]["test"]
    assert not np.array_equal(values[1].Q, states[1].Q)
    assert values[2][alg.BACKUPS] != states[2][alg.BACKUPS]


# ----------------------------------------------------------------------- stochastic tasks
SLIP = 0.2  # the share of moves that slip, half to each side (FrozenLake's slippery ice: 2/3)
SLIP_COST = 1e-3  # a slipped move's reward is its move's less this: the rewards show each slip


def slippery(env, starts=None):
    """The map made stochastic, as slippery ice is: each action moves as intended with
    probability 1 - SLIP, else to one side or the other (the grid's actions are up, down,
    left, right: a ^ 2 and a ^ 3 are the two across), each outcome with its own move's
    reward; ``starts``: (probability, state) pairs a restart draws from."""
    n_states, n_actions = env.next_state.shape
    outcomes = [[(1 - SLIP, int(env.next_state[s, a]), float(env.reward[s, a]), 0),
                 *((SLIP / 2, int(env.next_state[s, a ^ k]), float(env.reward[s, a ^ k]) - SLIP_COST,
                    0) for k in (2, 3))]
                for s in range(n_states) for a in range(n_actions)]
    fields = {name: getattr(env, name) for name in TabularEnv.FIELDS}
    return TabularEnv(**{**fields, **stochastic_tables(outcomes, n_actions, starts)})


# Each learner, and the parts that read outcomes that vary (the model's successors, the
# outcome counts of the confident predicate and of the prior); the draws are the loop's
# alone, so the other methods' parts are the deterministic cases' (each combination is a
# kernel of its own to compile: the cases are few).
STOCHASTIC_PARTS = (("q_learning", "no_transfer"), ("q_learning", "prediction_confident"),
                    ("model_based", "no_transfer"), ("model_based", "prediction_novel"),
                    ("model_based", "prediction_prior"))
# ... and every other learner with predictions (its update of real and predicted outcomes);
# of the Dyna controls one, whose model of drawn outcomes (the latest) is every one's
# (dyna_q.plan: they differ only in the update their deterministic cases check)
STOCHASTIC_CASES = (*STOCHASTIC_PARTS, *((learner, "prediction_novel")
                                         for learner in FIGURE_LEARNERS + CONTROL_LEARNERS[:1]
                                         if learner not in dict(STOCHASTIC_PARTS)))


STOCHASTIC_STEPS = (3000, 8000)  # training, test: thousands of slips and restarts each


@pytest.mark.parametrize("learner, case", STOCHASTIC_CASES)
def test_kernel_equals_the_reference_agent_on_a_stochastic_task(maps, learner, case):
    """Slippery versions of both maps, the test task restarting at one of two states: the
    kernel draws each outcome and start from the run's stream where there is a choice, as
    the reference agent does, so both follow one trajectory, bit for bit."""
    train_env, test_env = maps["restart"]
    second = int(np.flatnonzero(~test_env.terminal)[5])  # another open cell
    stochastic = {"restart": (slippery(train_env),
                              slippery(test_env, [(0.5, int(test_env.start)), (0.5, second)]))}
    p, ak, ref, out = _both(stochastic, learner, case, steps=STOCHASTIC_STEPS)
    rewards, ek, counters = _assert_same(ak, ref, out)
    # the outcomes were drawn: about SLIP of the moves slipped (their rewards say so)
    intended = np.unique(test_env.reward)
    slipped = np.mean(~np.isin(rewards, intended))
    assert 0.5 * SLIP < slipped < 1.5 * SLIP
    # and the restarts were drawn: with the start alone, the same seed goes another way
    one_start = slippery(test_env)
    ek1 = alg.new_env_knowledge(one_start.next_state.shape[0], 4, 10.0, p.learner)
    alone, _ = alg.run_task(one_start, ek1, alg.new_agent_knowledge(ak.T_a.size, 2, 10.0), p,
                            STOCHASTIC_STEPS[1], 12)
    assert not np.array_equal(alone, rewards)
