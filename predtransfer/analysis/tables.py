"""Markdown tables (one helper writes every table of the reports), and the tables of stored
results: results/summary.md's cost of learning, convergence and zero crossing per condition,
the grid runs' greedy policies against the optimum, and the network's gap to the optimal
policy."""
import numpy as np

from ..learners import WORK, work_per_step
from ..run import store
from .labels import best_variants, condition_label, predicates_compared
from .statistics import BOOTSTRAP_SEED, bootstrap_mean_ci, km_median


def markdown_table(header, rows) -> list:
    """A Markdown table's lines: the header, its rule, and a line per row (its cells as text)."""
    return (["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
            + ["| " + " | ".join(map(str, row)) + " |" for row in rows])


def _interval(values, n_boot):
    values = np.asarray(values, dtype=float)
    values = values[~np.isnan(values)]
    if len(values) == 0:
        return "never"
    mean, lo, hi = bootstrap_mean_ci(values, n_boot, BOOTSTRAP_SEED)
    return f"{mean:,.0f} [{lo:,.0f}, {hi:,.0f}]"


def km_text(km) -> str:
    """A Kaplan-Meier median [its 95% interval], 'not reached' where it is later than the runs'
    end."""
    lo, mid, hi = ("not reached" if km[k] is None else f"{km[k]:,.0f}"
                   for k in ("ci_low", "median", "ci_high"))
    return f"{mid} [{lo}, {hi}]"


def summary_table(results_dir, n_boot: int = 2000) -> str:
    """Markdown: cost of learning and convergence step, mean [95% CI], per condition."""
    rows = []
    for figure in store.figures_stored(results_dir):
        summary = store.load_summary(store.runs_dir(results_dir, figure))
        if summary.empty:
            continue
        shown = best_variants(summary)
        compared = predicates_compared(summary)
        for (learner, method, variant), g in shown.groupby(["learner", "method", "variant"],
                                                           sort=False):
            zc = g.zero_crossing_step.astype(float)
            rows.append([figure, g.env.iloc[0], learner, condition_label(method, variant, compared),
                         _interval(g.cost_of_learning, n_boot),
                         _interval(g.convergence_step, n_boot),
                         f"{_interval(zc, n_boot)} ({int(zc.notna().sum())}/{len(g)})"])
    return "\n".join(markdown_table(
        ["figure", "test map", "learner", "method", "cost of learning", "convergence step",
         "zero crossing (runs that recoup)"], rows)) + "\n"


def gap_table(results_dir, n_boot: int = 2000) -> str:
    """Markdown: the network's final greedy policies against the optimal one (Fig. 9)."""
    lines = []
    for figure in store.figures_stored(results_dir):
        summary = store.load_summary(store.runs_dir(results_dir, figure))
        if "gap_to_optimal" not in summary or summary.gap_to_optimal.isna().all():
            continue
        optimal = summary.optimal_reward_per_step.astype(float)
        lines += [f"Expected reward per transmission of each method's final greedy policy "
                  f"({figure}; the optimal policy, by value iteration: {optimal.mean():.3f}); "
                  "mean [95% CI] over seeds.", ""]
        rows = []
        for (learner, method, variant), g in best_variants(summary).groupby(
                ["learner", "method", "variant"], sort=False):
            values = [bootstrap_mean_ci(g[c].astype(float).to_numpy(), n_boot, BOOTSTRAP_SEED)
                      for c in ("greedy_reward_per_step", "gap_to_optimal")]
            rows.append([learner, condition_label(method, variant)]
                        + [f"{m:.3f} [{lo:.3f}, {hi:.3f}]" for m, lo, hi in values])
        lines += markdown_table(["learner", "method", "greedy policy", "gap to optimal"], rows)
        lines.append("")
    return "\n".join(lines)


def optimality_table(results_dir, n_boot: int = 2000) -> str:
    """Markdown: per condition of the runs that valued their greedy policy exactly (grid
    figures: envs/grid/domain.py), the final policy gap and the time to an epsilon-optimal
    policy, mean [95% CI] over seeds, and how many runs end epsilon-optimal."""
    rows = []
    for figure in store.figures_stored(results_dir):
        runs = store.runs_dir(results_dir, figure)
        summary = store.load_summary(runs)
        if "final_policy_gap" not in summary or summary.final_policy_gap.isna().all():
            continue
        summary = store.with_lengths(summary, store.manifest_config(runs)["run"])
        compared = predicates_compared(summary)
        for (learner, method, variant), g in best_variants(summary).groupby(
                ["learner", "method", "variant"], sort=False):
            gap = bootstrap_mean_ci(g.final_policy_gap.astype(float).to_numpy(), n_boot,
                                    BOOTSTRAP_SEED)
            optimal = float(g.optimal_reward_per_step.astype(float).mean())
            ends = g.ends_epsilon_optimal.astype(float)
            times = np.minimum(g.epsilon_optimal_step.astype(float), g.steps.astype(float))
            rows.append([figure, g.env.iloc[0], learner,
                         condition_label(method, variant, compared),
                         f"{optimal:.4f}", f"{gap[0]:.4f} [{gap[1]:.4f}, {gap[2]:.4f}]",
                         km_text(km_median(times, ends)), _interval(times, n_boot),
                         f"{int(ends.sum())}/{len(g)}"])
    if not rows:
        return ""
    return "\n".join([
        "The greedy policy of each run's Q against the optimal one (value iteration on the "
        "test map's true tables, gamma as the learner's), in reward per step from the start "
        "(the slope of the curve the policy would draw), mean [95% CI] over seeds: the final "
        "gap (optimal less greedy); and the time to an epsilon-optimal policy, the first "
        "checkpoint (log-spaced: run.policy_spacing) from which the policy stays so, a run "
        "that does not end epsilon-optimal censored at its length: the Kaplan-Meier median "
        "[95% CI] (not reached: later than the runs' end) and the restricted mean (a censored "
        "run counted at its length) [95% CI].",
        "", *markdown_table(["figure", "test map", "learner", "method",
                             "optimal reward per step", "final policy gap",
                             "epsilon-optimal from step (median)", "(restricted mean)",
                             "runs ending epsilon-optimal"], rows)]) + "\n"


def work_table(results_dir) -> str:
    """Markdown: per condition, the work a test step (means over seeds), as the learner that
    ran it counts it (learners/: work): value updates (single Q-value updates: Q-learning's
    updates, Dyna-Q's and its planning updates), state backups (prioritized sweeping's), model
    updates (transitions entering a learned model) and predictions used; what a
    compute-matched control must match."""
    rows = []
    for figure in store.figures_stored(results_dir):
        summary = store.load_summary(store.runs_dir(results_dir, figure))
        if summary.empty or "backups_per_step" not in summary:
            continue
        compared = predicates_compared(summary)
        work = work_per_step(best_variants(summary))
        for (learner, method, variant), g in work.groupby(["learner", "method", "variant"],
                                                          sort=False):
            rows.append([figure, g.env.iloc[0], learner,
                         condition_label(method, variant, compared),
                         *(f"{g[f'{k}_per_step'].astype(float).mean():.2f}" for k in WORK),
                         f"{g.predictions_per_step.astype(float).mean():.2f}"])
    if not rows:
        return ""
    return "\n".join([
        "The work of each condition a test step, mean over seeds: value updates (single "
        "Q-value updates: Q-learning's, and Dyna-Q's planning updates), state backups "
        "(prioritized sweeping's, each backing up every tried action of a state), model "
        "updates (transitions, real or predicted, entering a learned model) and predictions "
        "used (predtransfer/learners/: work). A compute-matched control binds when it spends "
        "at least 90% of prediction's (value updates for Q-learning, backups for the "
        "model-based learner: CLAIMS.md).", "",
        *markdown_table(["figure", "test map", "learner", "method", "value updates",
                         "state backups", "model updates", "predictions"], rows)]) + "\n"
