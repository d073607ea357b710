"""The authors' own program as an oracle: ``variant=authors_code`` against their C# code's runs.

results/reference/authors_csharp_<map>.csv holds per-seed numbers measured from the authors'
published program (echalmers/MultiLevelRL, run on our maps; its README beside it says how).
The project's side is the figure ``authors_csharp`` (conf/figure/authors_csharp.yaml) run
under ``variant=authors_code`` with the CSV's t_e, one figure per map named
``authors_csharp_<map>`` (``run_overrides``); ``compare`` sets the two side by side.

The rule, for each learner, method and metric (cost of learning, step of the minimum, first
step back at 0, final cumulative reward): Welch's two one-sided tests (statsmodels'
``ttost_ind``, unequal variances, level 5%) that the two programs' means differ by less than
a margin of MARGIN_SHARE (a tenth) of the authors' own transfer effect on that metric, |their
prediction's mean - their no transfer's mean| for that learner. Why that margin: the variant
must reproduce their program to within a small part of the effect the paper is about. A
margin of a share of the metric's own mean would test nothing useful: 5% of a cost of -13 is
0.65 where seeds spread by 4, which 10 seeds cannot show, while 5% of a final reward of 37,000
(1,850) is seven times the transfer effect it should resolve (246). An equivalence test,
because "a test that does not reject" alone is what too few or too noisy runs give:
equivalence has to be shown.

Beside it, Welch's two-sided t-test of no difference, Holm-corrected over the comparisons at a
family-wise 1%, must not reject. The equivalence margin alone lets through a change that is
small against a large transfer effect but far outside the seeds' spread (Q-learning's
exploration 0.1 -> 0.05 moves its final reward by 1,487, 45 standard deviations, inside a
margin of 2,162); the no-difference test alone lets through anything where seeds spread
widely. Holm keeps the chance that a faithful variant fails this test at most 1%.

A comparison is *equivalent* when its TOST rejects and its no-difference test does not;
*different* when the no-difference test rejects; else *not shown equivalent*. The check
passes when every comparison is equivalent: a pass that needs all of its equivalence tests is
an intersection-union test, which holds its 5% level without a multiplicity correction.
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf
from scipy.stats import ttest_ind
from statsmodels.stats.weightstats import ttost_ind

from ..envs.grid import env as grid
from ..errors import InputError, exit_status
from ..run import store
from ..run.conditions import conditions
from ..run.store import SHOWCASE
from .statistics import holm

REFERENCE_DIR = SHOWCASE / "reference"
FIGURE = "authors_csharp"           # conf/figure/authors_csharp.yaml
VARIANT = "authors_code"
METRICS = ("cost_of_learning", "step_of_minimum", "zero_crossing_step",
           "final_cumulative_reward")
METRIC_NAMES = {"cost_of_learning": "cost of learning", "step_of_minimum": "step of the minimum",
                "zero_crossing_step": "back at 0 (step)",
                "final_cumulative_reward": "final cumulative reward"}
METHODS = ("no_transfer", "prediction")  # the transfer effect: prediction - no transfer
MARGIN_SHARE = 0.10
ALPHA = 0.05             # the equivalence tests'
ALPHA_DIFFERENCE = 0.01  # the no-difference tests', family-wise (Holm)
EQUIVALENT, DIFFERENT, NOT_SHOWN = "equivalent", "different", "not shown equivalent"
REPORT = "AUTHORS_CSHARP.md"  # written into the results folder of the runs
# How the authors' program was run (the README beside the CSV): the project's runs must match
RUN = {"train_steps": 400_000, "steps": 400_000}
TRAIN_MAP = "train"


def reference_path(test_map: str) -> Path:
    return REFERENCE_DIR / f"authors_csharp_{test_map}.csv"


def reference_maps() -> list:
    """The test maps the authors' program has been run on (a CSV each)."""
    return sorted(p.stem[len(FIGURE) + 1:] for p in REFERENCE_DIR.glob(f"{FIGURE}_*.csv"))


def figure_for(test_map: str) -> str:
    return f"{FIGURE}_{test_map}"


def run_overrides(reference: pd.DataFrame, test_map: str) -> list:
    """The command line of the project's side of a reference table: the figure, the variant,
    the map, the CSV's t_e per learner for the prediction runs, as many seeds."""
    t_e = reference[reference.method == "prediction"].groupby("learner").t_e.first()
    return [f"figure={FIGURE}", f"variant={VARIANT}", f"env.test_map={test_map}",
            f"figure.name={figure_for(test_map)}",
            *(f"method.prediction.t_e.{learner}={int(v)}" for learner, v in t_e.items()),
            f"run.seeds={reference.seed.nunique()}"]


def load_reference(path: Path) -> pd.DataFrame:
    """The authors' per-seed table; one line naming the file if a column is missing."""
    try:
        table = pd.read_csv(path)
    except (OSError, pd.errors.ParserError) as e:
        raise InputError(str(path), f"cannot read the authors' reference table ({e})") from None
    missing = {"learner", "method", "seed", "t_e", *METRICS} - set(table.columns)
    if missing:
        raise InputError(str(path), f"lacks the columns {sorted(missing)}")
    return table


def check_conditions(reference: pd.DataFrame, ours: pd.DataFrame, params: dict) -> None:
    """The project's runs are those of the reference: the same learners and methods, the CSV's
    t_e for each learner's prediction runs (``params``: (learner, method) -> the runs' Params)."""
    for (learner, method), rows in reference.groupby(["learner", "method"]):
        if ((ours.learner == learner) & (ours.method == method)).sum() == 0:
            raise InputError(f"{learner}/{method}", "no stored run of the project to compare")
        if method == "prediction":
            t_e = int(rows.t_e.iloc[0])
            got = params[(learner, method)]["t_e"]
            if got != t_e:
                raise InputError(f"method.prediction.t_e.{learner}",
                                 f"the stored runs used {got}, the authors' runs {t_e}")


def margins(reference: pd.DataFrame) -> dict:
    """(learner, metric) -> MARGIN_SHARE x |the authors' transfer effect on the metric|."""
    means = reference.groupby(["learner", "method"])[list(METRICS)].mean()
    return {(learner, metric): MARGIN_SHARE * abs(means.loc[(learner, METHODS[1]), metric]
                                                  - means.loc[(learner, METHODS[0]), metric])
            for learner in means.index.get_level_values(0).unique() for metric in METRICS}


def tost(x: np.ndarray, y: np.ndarray, margin: float) -> float:
    """The TOST p-value of |mean(x) - mean(y)| < margin (Welch): 1 where either side is
    missing a value (a run that never came back to 0); where neither side varies, 0 exactly
    when the difference is within the margin (the t statistics are infinite)."""
    if np.isnan(x).any() or np.isnan(y).any() or len(x) < 2 or len(y) < 2 or margin <= 0:
        return 1.0
    if x.std() == 0 and y.std() == 0:
        return 0.0 if abs(x.mean() - y.mean()) < margin else 1.0
    return float(ttost_ind(x, y, -margin, margin, usevar="unequal")[0])


def no_difference(x: np.ndarray, y: np.ndarray) -> float:
    """Welch's two-sided p-value of equal means: 0 where one side misses a value the other
    has (a run that never came back to 0) or neither varies and they differ, 1 where both are
    all missing or equal constants, or a side has fewer than two values."""
    if len(x) < 2 or len(y) < 2:
        return 1.0  # no variance to test against
    nx, ny = np.isnan(x), np.isnan(y)
    if nx.any() or ny.any():
        return 1.0 if nx.all() and ny.all() else 0.0
    if x.std() == 0 and y.std() == 0:
        return 1.0 if x.mean() == y.mean() else 0.0
    return float(ttest_ind(x, y, equal_var=False).pvalue)


def compare(reference: pd.DataFrame, ours: pd.DataFrame) -> pd.DataFrame:
    """One row per learner, method and metric: both programs' mean and s.d., the difference
    (ours - theirs), the margin, the TOST p-value, the no-difference p-value (raw and Holm's
    over all rows) and the verdict. A condition of the reference that ``ours`` lacks is left
    out (check_conditions is what demands them all)."""
    margin = margins(reference)
    rows = []
    for (learner, method), theirs in reference.groupby(["learner", "method"], sort=False):
        mine = ours[(ours.learner == learner) & (ours.method == method)]
        if mine.empty:
            continue
        for metric in METRICS:
            x = mine[metric].to_numpy(float)
            y = theirs[metric].to_numpy(float)
            rows.append(dict(learner=learner, method=method, metric=metric,
                             authors_mean=y.mean(), authors_sd=y.std(ddof=1), authors_n=len(y),
                             ours_mean=x.mean(), ours_sd=x.std(ddof=1), ours_n=len(x),
                             ours_never=int(np.isnan(x).sum()),
                             difference=x.mean() - y.mean(), margin=margin[(learner, metric)],
                             p_value=tost(x, y, margin[(learner, metric)]),
                             p_difference=no_difference(x, y)))
    out = pd.DataFrame(rows)
    out["p_difference_holm"] = holm(out.p_difference)
    out["verdict"] = [DIFFERENT if ph < ALPHA_DIFFERENCE else EQUIVALENT if p < ALPHA
                      else NOT_SHOWN for p, ph in zip(out.p_value, out.p_difference_holm)]
    return out


def project_runs(results_dir, figure):
    """The project's stored runs of a figure (summary rows), each condition's Params, and
    the test map; one line naming the key where their run lengths or training map are not
    those of the authors' runs."""
    directory = store.runs_dir(results_dir, figure)
    summary = store.load_summary(directory)
    if summary.empty:
        raise InputError(str(directory), "no stored runs: python -m predtransfer "
                         f"figure={FIGURE} variant={VARIANT} run.results_dir=...")
    if set(summary.config_variant) != {VARIANT}:
        raise InputError(str(directory), f"its runs are not all variant={VARIANT}'s")
    config = store.manifest_config(directory)
    for k, v in RUN.items():
        if config["run"][k] != v:
            raise InputError(f"run.{k}", f"the stored runs have {config['run'][k]}, the "
                             f"authors' runs {v}")
    if shipped_map(config["env"]["train_map"]) != TRAIN_MAP:
        raise InputError("env.train_map", f"the authors' runs trained in the shipped {TRAIN_MAP}")
    test_map = reference_map(config["env"]["test_map"])
    if test_map is None:
        raise InputError("env.test_map", f"no run of the authors' program in "
                         f"{config['env']['test_map']} ({REFERENCE_DIR} has "
                         f"{sorted(p.stem for p in REFERENCE_DIR.glob('authors_csharp_*.csv'))})")
    params = {(c["learner"], c["method"]): c["params"]
              for c in conditions(OmegaConf.create(config))}
    return summary, params, test_map


def shipped_map(name: str):
    """The name of a shipped grid map (``test1``) that ``name`` resolves to, else None: the
    authors' program ran on the shipped files, not on a user's map of the same name."""
    path = grid.resolve_map_path(name).resolve()
    return path.stem if path.parent == grid.MAPS_DIR.resolve() else None


def reference_map(name: str):
    """The shipped test map ``name`` resolves to if the authors' program was run on it (it
    has a reference table), else None."""
    test_map = shipped_map(name)
    return test_map if test_map is not None and reference_path(test_map).exists() else None


def comparison(results_dir, figure) -> tuple:
    """(the comparison's rows, the test map) for the stored runs of a figure."""
    ours, params, test_map = project_runs(results_dir, figure)
    reference = load_reference(reference_path(test_map))
    check_conditions(reference, ours, params)
    return compare(reference, ours), test_map


def comparisons(results_dir) -> dict:
    """test map -> its comparison's rows, for every stored figure of the authors' runs."""
    figures = [f for f in store.figures_stored(results_dir) if f.startswith(FIGURE)]
    if not figures:
        raise InputError(str(results_dir), "no stored runs of the authors' conditions: make "
                         f"figures runs them (python -m predtransfer figure={FIGURE} "
                         f"variant={VARIANT} run.results_dir=...)")
    out = {}
    for figure in figures:
        rows, test_map = comparison(results_dir, figure)
        out[test_map] = rows
    return dict(sorted(out.items()))


def _number(x: float) -> str:
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:,.1f}"


def _mean_sd(mean, sd, never=0, n=0) -> str:
    if never and never == n:
        return f"never ({never} of {n})"
    return f"{_number(mean)} ± {_number(sd)}" + (f" ({never} never)" if never else "")


def full_table(rows: pd.DataFrame) -> str:
    """Every comparison: means ± s.d., difference, margin, TOST p and verdict."""
    out = ["| learner | method | metric | authors' C# | project authors_code | difference | "
           "margin | TOST p | no-difference p (Holm) | verdict |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows.itertuples():
        difference = "" if np.isnan(r.difference) else _number(r.difference)
        out.append(f"| {r.learner} | {r.method} | {METRIC_NAMES[r.metric]} | "
                   f"{_mean_sd(r.authors_mean, r.authors_sd)} | "
                   f"{_mean_sd(r.ours_mean, r.ours_sd, r.ours_never, r.ours_n)} | {difference} | "
                   f"{_number(r.margin)} | {r.p_value:.2g} | {r.p_difference_holm:.2g} | "
                   f"{r.verdict} |")
    return "\n".join(out)


def side_by_side(rows: pd.DataFrame) -> str:
    """The short table: per learner and method, each program's cost, final reward and first
    step back at 0 (mean ± s.d.), and how many of its metrics were shown equivalent."""
    out = ["| learner | method | authors' C#: cost, final, back at 0 | project authors_code: "
           "cost, final, back at 0 | shown equivalent |", "|---|---|---|---|---|"]
    shown = ("cost_of_learning", "final_cumulative_reward", "zero_crossing_step")
    for (learner, method), group in rows.groupby(["learner", "method"], sort=False):
        by = group.set_index("metric")
        theirs = ", ".join(_mean_sd(by.authors_mean[m], by.authors_sd[m]) for m in shown)
        mine = ", ".join(_mean_sd(by.ours_mean[m], by.ours_sd[m], by.ours_never[m],
                                  by.ours_n[m]) for m in shown)
        n_eq = int((group.verdict == EQUIVALENT).sum())
        out.append(f"| {learner} | {method} | {theirs} | {mine} | {n_eq} of {len(group)} |")
    return "\n".join(out)


def per_map(by_map: dict) -> str:
    """One row per test map: seeds, and how many comparisons came out which way."""
    out = ["| test map | seeds (theirs, ours) | equivalent | not shown equivalent | different |",
           "|---|---|---|---|---|"]
    for test_map, rows in by_map.items():
        counts = rows.verdict.value_counts()
        out.append(f"| {test_map} | {int(rows.authors_n.min())}, {int(rows.ours_n.min())} | "
                   + " | ".join(f"{int(counts.get(v, 0))} of {len(rows)}"
                                for v in (EQUIVALENT, NOT_SHOWN, DIFFERENT)) + " |")
    return "\n".join(out)


def report(by_map: dict) -> str:
    parts = ["# The authors' C# program beside variant=authors_code", "",
             "The rule (predtransfer/analysis/authors.py): Welch's TOST at 5% with a margin of "
             f"{MARGIN_SHARE:.0%} of the authors' own transfer effect (prediction - no "
             "transfer) on the metric, for the learner, and Welch's t-test of no difference, "
             "Holm-corrected at a family-wise 1% over a map's comparisons, not rejecting; a "
             "map's check passes when every comparison is equivalent. Data: "
             "results/reference/authors_csharp_<map>.csv (README.md there).", "",
             per_map(by_map)]
    for test_map, rows in by_map.items():
        parts += ["", f"## {test_map}", "", side_by_side(rows), "", full_table(rows)]
    return "\n".join(parts) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.analysis.authors",
                                 description="Compare the stored authors_csharp runs of a "
                                             "results folder with the authors' C# runs.")
    ap.add_argument("results_dir", help="the results folder of the variant=authors_code runs "
                    "(make plots: results/variants/authors_code)")
    args = ap.parse_args(argv)

    def body():
        store.check_results_dir(args.results_dir, "results folder")
        text = report(comparisons(args.results_dir))
        out = Path(args.results_dir) / REPORT
        store.atomic_write(out, lambda tmp: tmp.write_text(text))
        print(text)
        print(f"report -> {out}")

    return exit_status("predtransfer.analysis.authors", body)


if __name__ == "__main__":
    sys.exit(main())
