"""How conditions are named and which variant of a method is shown: shared by the figures,
the tables and the claims."""
import pandas as pd

from ..learners import LEARNERS
from ..run.conditions import TUNING

METHOD_STYLE = {
    "no_transfer": ("no transfer", "black"),
    "shared_features": ("transfer by shared features", "tab:orange"),
    "abstract_policy": ("transfer by abstract policy", "tab:green"),
    "prediction": ("transfer by prediction", "tab:blue"),
    "prediction_scratch": ("prediction learned in the test task only", "tab:cyan"),
    "compute_matched": ("no transfer, compute-matched", "tab:gray"),
}
RATE_METHODS = {"noisy_prediction": "errors", "sensing_prediction": "sensing errors in training"}
LEARNER_NAMES = {name: m.TITLE for name, m in LEARNERS.items()}


def best_variants(summary: pd.DataFrame) -> pd.DataFrame:
    """Keep one variant of abstract policy per learner, the tau of the highest mean final
    reward (the paper reports the best tau): on its tuning runs (run/conditions.py, TUNING)
    where they were run, else on the scored runs themselves; the tuning runs are never shown.
    Other methods keep all their variants."""
    keep = []
    for (learner, method), g in summary.groupby(["learner", "method"], sort=False):
        if method == "abstract_policy":
            tuning = g["variant"].str.startswith(TUNING)
            judged = g[tuning].assign(variant=g["variant"].str[len(TUNING):]) if tuning.any() else g
            g = g[~tuning]
            means = judged.groupby("variant")["final_cumulative_reward"].mean()
            best = means[means.index.isin(g["variant"])].idxmax()
            g = g[g["variant"] == best]
        keep.append(g)
    return pd.concat(keep, ignore_index=True)


def condition_label(method: str, variant: str, predicates_compared: bool = False) -> str:
    """A condition's legend and table label; ``predicates_compared``: the figure shows several
    readings of the predicate, so every prediction curve names its own."""
    if method in RATE_METHODS:
        return f"prediction, {variant.replace('p=', '')} {RATE_METHODS[method]}"
    name = METHOD_STYLE[method][0]
    if method == "prediction" and (predicates_compared or variant not in ("", "novel")):
        return f"{name} ({variant} predicate)"
    return f"{name} ({variant.replace('tau=', 'τ=')})" if method == "abstract_policy" else name


def predicates_compared(summary) -> bool:
    return summary[summary.method == "prediction"].variant.nunique() > 1
