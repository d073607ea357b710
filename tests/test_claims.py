"""The claims report's verdict rule on summaries whose answer is known."""
import numpy as np
import pandas as pd
import pytest

from predtransfer import claims

RNG = np.random.default_rng(0)


def _summary(cost, conv, final, n=12):
    """Seed-to-seed noise shared by every method (as common random numbers make it), so each
    paired difference is exactly the difference of the given means."""
    noise = RNG.standard_normal((n, 3)) * 50
    rows = []
    for method, variant in (("no_transfer", ""), ("shared_features", ""),
                            ("abstract_policy", "tau=100"), ("prediction", "novel")):
        for seed in range(n):
            rows.append(dict(figure="fig3", env="test1", learner="q_learning", method=method,
                             variant=variant, seed=seed,
                             cost_of_learning=cost[method] + noise[seed, 0],
                             convergence_step=conv[method] + noise[seed, 1],
                             final_cumulative_reward=final[method] + noise[seed, 2]))
    return pd.DataFrame(rows)


def test_verdicts_follow_the_stated_rule():
    same = {"no_transfer": 0, "shared_features": 0, "abstract_policy": 0, "prediction": 0}
    better = {"no_transfer": -100, "shared_features": -100, "abstract_policy": -100,
              "prediction": -10}
    later = {"no_transfer": 500, "shared_features": 500, "abstract_policy": 500, "prediction": 100}
    out = {c["claim"]: c for c in claims.grid_claims(_summary(better, later, same))}
    assert out["G1"]["verdict"] == claims.REPRODUCED
    assert out["G2"]["verdict"] == claims.REPRODUCED
    assert out["G3"]["verdict"] == claims.REPRODUCED  # shared features equal to no transfer
    worse = {**better, "prediction": -300}
    sf_helps = {**same, "shared_features": 50}
    out = {c["claim"]: c for c in claims.grid_claims(_summary(worse, same, sf_helps))}
    assert out["G1"]["verdict"] == claims.NOT_REPRODUCED
    assert out["G1"]["comparisons"][0]["difference"] == pytest.approx(-200)
    assert out["G2"]["verdict"] == claims.INCONCLUSIVE  # equal convergence: interval spans 0
    assert out["G3"]["verdict"] == claims.NOT_REPRODUCED


def test_robot_verdicts_follow_the_stated_rule():
    zero = {"no_transfer": 0, "shared_features": 0, "abstract_policy": 0, "prediction": 0}
    s = _summary({**zero, "shared_features": -100}, {**zero, "no_transfer": 500,
                                                     "abstract_policy": -500}, zero)
    s["figure"], s["env"] = "fig8", "test"
    s["asymptotic_slope"] = np.where(s.method == "abstract_policy", 0.0, 0.2)
    s["prediction_accuracy"] = np.where(s.method == "prediction", 0.74 + 0.01 * (s.seed % 3 - 1),
                                        np.nan)
    out = {c["claim"]: c for c in claims.robot_claims(s)}
    assert out["R1"]["verdict"] == claims.REPRODUCED            # 73-75% around 74%
    assert out["R2"]["verdict"] == claims.REPRODUCED            # 500 steps sooner
    assert out["R3"]["verdict"] == claims.REPRODUCED            # sooner still, lower slope
    assert out["R4"]["verdict"] == claims.INCONCLUSIVE          # worse cost, equal final reward
    s["prediction_accuracy"] -= 0.2
    assert claims.robot_claims(s)[0]["verdict"] == claims.NOT_REPRODUCED


def test_network_verdicts_follow_the_stated_rule():
    s = _summary({"no_transfer": 0, "shared_features": 0, "abstract_policy": 0, "prediction": 0},
                 {"no_transfer": 500, "shared_features": 400, "abstract_policy": 300,
                  "prediction": 100},
                 {"no_transfer": 0, "shared_features": 100, "abstract_policy": 50,
                  "prediction": 300})
    s["figure"], s["env"] = "fig9", "mesh64"
    out = {c["claim"]: c["verdict"] for c in claims.network_claims(s)}
    assert out == {"N1": claims.REPRODUCED, "N2": claims.NOT_REPRODUCED,
                   "N3": claims.REPRODUCED}
