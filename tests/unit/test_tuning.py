"""The tuning study's trials (studies/tuning.py): the same budget for every method, the
paper's values first, the rest a seeded draw without repeats from the declared grid."""
import itertools

from omegaconf import OmegaConf

from predtransfer.studies import tuning
from tests.helpers import make_cfg

SPEC = OmegaConf.create({
    "budget": {"q_learning": 5, "model_based": 6},
    "sampler_seed": 3,
    "space": {"q_learning": {"learner.alpha": [0.1, 0.2, 0.5], "learner.q_init": [0.0, 10.0]},
              "model_based": {"learner.model_based.epsilon": [0.0, 0.1],
                              "learner.q_init": [0.0, 10.0]}},
    "method_space": {"abstract_policy": {"learner.q_init": None,
                                         "method.abstract_policy.q_init": [0.0, 10.0],
                                         "method.abstract_policy.taus": [[100], [1000]]}},
})


def test_every_method_gets_the_budget_with_the_paper_s_values_first():
    base = make_cfg(["figure=fig3"])
    for method in ("no_transfer", "prediction", "abstract_policy"):
        got = tuning.trials(SPEC, "q_learning", method, base)
        grid = tuning.grid(SPEC, "q_learning", method)
        assert len(got) == 5  # 6 or 12 points in the grid: a draw of 5, whatever its size
        assert len({tuple(map(str, t.values())) for t in got}) == 5  # no repeats
        assert all(list(t) == list(grid) for t in got)
        assert all(t in [dict(zip(grid, p)) for p in itertools.product(*grid.values())]
                   for t in got)
        assert got == tuning.trials(SPEC, "q_learning", method, base)  # seeded
    paper = tuning.trials(SPEC, "q_learning", "no_transfer", base)[0]
    assert paper == {"learner.alpha": 0.2, "learner.q_init": 10.0}  # conf/learner/tabular.yaml
    ap = tuning.trials(SPEC, "q_learning", "abstract_policy", base)[0]
    # the learner's initial Q is not abstract policy's; its four taus are not one value, so
    # the first declared stands for them
    assert ap == {"learner.alpha": 0.2, "method.abstract_policy.q_init": 0.0,
                  "method.abstract_policy.taus": [100]}
    # a grid no larger than the budget is run whole
    whole = tuning.trials(SPEC, "model_based", "no_transfer", base)
    assert len(whole) == 4 and whole[0] == {"learner.model_based.epsilon": 0.0,
                                            "learner.q_init": 10.0}


def test_a_trial_is_overrides_yaml_reads_back():
    trial = {"learner.alpha": 0.5, "method.abstract_policy.taus": [1000]}
    assert tuning.overrides_of(trial) == ["learner.alpha=0.5",
                                          "method.abstract_policy.taus=[1000]"]
    assert OmegaConf.to_container(OmegaConf.from_dotlist(tuning.overrides_of(trial))) == {
        "learner": {"alpha": 0.5}, "method": {"abstract_policy": {"taus": [1000]}}}


def test_the_tuning_verdict_in_two_sentences_by_hand():
    """Q prediction's pick (trial 2, -10) gains 30 on its paper values (-40); MB
    no_transfer's (trial 1, -95) gains 5 on -100; Q no_transfer keeps the paper's (trial
    0): 2 of 3 tuned away, the most gained by Q prediction, the least by MB no_transfer."""
    import pandas as pd

    from predtransfer.studies import tuning
    table = pd.DataFrame([
        ("q_learning", "prediction", 0, -40.0), ("q_learning", "prediction", 2, -10.0),
        ("model_based", "no_transfer", 0, -100.0), ("model_based", "no_transfer", 1, -95.0),
        ("q_learning", "no_transfer", 0, -50.0)],
        columns=["learner", "method", "trial", "objective"])
    picked = {("q_learning", "prediction"): {"trial": 2, "objective": -10.0},
              ("model_based", "no_transfer"): {"trial": 1, "objective": -95.0},
              ("q_learning", "no_transfer"): {"trial": 0, "objective": -50.0}}
    said = tuning.verdict_sentences(table, picked)
    assert said[0].startswith("2 of 3 (learner, method) are tuned away")
    assert said[1] == ("The tuned values gain most for Q prediction (+30.0 in mean cost of "
                       "learning) and least for MB no_transfer (+5.0).")
