"""Figures from stored results only (``python -m predtransfer.analysis.figures`` redraws all).

Every figure is written as PNG and PDF to <results_dir>/figures/. Curves are the mean
cumulative reward over seeds with a 95% percentile-bootstrap band (seeded); the right-hand
panels zoom on the early phase where the cost of learning is read.
"""
import argparse
import contextlib
import io
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from .. import envs  # noqa: E402
from ..envs.grid import env as grid  # noqa: E402
from ..envs.robot import domain as robot  # noqa: E402
from ..errors import InputError, exit_status  # noqa: E402
from ..run import store  # noqa: E402
from ..run.conditions import CONTROLS, conditions, error_rate_of  # noqa: E402
from . import authors, tables  # noqa: E402
from .labels import (LEARNER_NAMES, METHOD_STYLE, RATE_METHODS, best_variants,  # noqa: E402
                     condition_label, predicates_compared)
from .statistics import BOOTSTRAP_SEED, bootstrap_mean_ci  # noqa: E402

# The paper's Fig. 2 colours: blue walls, red lava, green goal; open space white.
MAP_COLOURS = ListedColormap(["white", "#1f4fbf", "#d62728", "#2ca02c"])


def figures_dir(results_dir) -> Path:
    d = Path(results_dir) / "figures"
    d.mkdir(parents=True, exist_ok=True)
    return d


def _save(fig, results_dir, name) -> None:
    out = figures_dir(results_dir)
    for ext in ("png", "pdf"):
        # no creation date in the PDFs, so an unchanged figure is an unchanged file
        fig.savefig(out / f"{name}.{ext}", dpi=130 if ext == "png" else None,
                    bbox_inches="tight", metadata={"CreationDate": None} if ext == "pdf" else None)
    plt.close(fig)
    print(f"[{name}] figure -> {out / name}.png, .pdf")


# ------------------------------------------------------------------------------- Fig. 2
def draw_maps(cfg) -> None:
    names = list(cfg.figure.maps)
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.6 * len(names)))
    for ax, name in zip(np.atleast_1d(axes), names):
        m = grid.load_map(str(name))
        ax.imshow(m.cells, cmap=MAP_COLOURS, vmin=0, vmax=3, interpolation="nearest")
        ax.text(m.start[0], m.start[1], "S", ha="center", va="center", fontsize=8,
                fontweight="bold")
        ax.set_title({"train": "training environment"}.get(m.name, m.name.replace(
            "test", "test environment #")), fontsize=10)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(cfg.figure.title)
    fig.tight_layout()
    _save(fig, cfg.run.results_dir, cfg.figure.name)


# ------------------------------------------------------------------------------- Fig. 7
def draw_enclosures(cfg) -> None:
    """The robot's enclosures to scale: walls, beacon, start pose, the x-y discretisation and
    the last successful trial of a trained agent (training and test tasks of seed 0)."""
    cond = conditions(cfg)[0]
    trials = robot.sample_trajectories(cond)
    fig, axes = plt.subplots(1, len(trials), figsize=(5.2 * len(trials), 5.2))
    for ax, (name, (enc, disc, path)) in zip(np.atleast_1d(axes), trials.items()):
        x0, y0, x1, y1 = enc.bounds
        for x in np.linspace(x0, x1, disc.nx + 1):
            ax.axvline(x, color="0.88", lw=0.5, zorder=0)
        for y in np.linspace(y0, y1, disc.ny + 1):
            ax.axhline(y, color="0.88", lw=0.5, zorder=0)
        for xa, ya, xb, yb in enc.walls:
            ax.plot([xa, xb], [ya, yb], color="#1f4fbf", lw=3, solid_capstyle="round")
        bx = enc.beacon[[0, 2]]
        by = enc.beacon[[1, 3]]
        ax.plot(bx, by, color="#2ca02c", lw=7, solid_capstyle="butt", label="beacon")
        sx, sy, heading = enc.start
        radius = float(cfg.env.robot.radius)
        ax.add_patch(plt.Circle((sx, sy), radius, fill=False, color="black", lw=1))
        ax.arrow(sx, sy, 1.4 * radius * np.cos(heading), 1.4 * radius * np.sin(heading),
                 head_width=0.06, color="black", length_includes_head=True)
        xy = np.array(path)
        ax.plot(xy[:, 0], xy[:, 1], color="tab:red", lw=1.2, alpha=0.85,
                label=f"last successful trial ({len(xy) - 1} actions)")
        ax.set_xlim(x0 - 0.1, x1 + 0.1)
        ax.set_ylim(y0 - 0.1, y1 + 0.1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title({"train": "training enclosure", "test": "test enclosure"}.get(name, name))
        # below the axes: an enclosure of the user's may have no empty corner
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2,
                  frameon=False)
    fig.suptitle(f"{cfg.figure.title} — {disc.nx} x {disc.ny} cells, trained agent: "
                 f"{condition_label(cond['method'], cond['variant'])}, seed 0")
    fig.tight_layout()
    _save(fig, cfg.run.results_dir, cfg.figure.name)


# ----------------------------------------------------------------------- curve figures
def _conditions_to_draw(summary):
    """(learner, method, variant) of every curve to draw, in stored order."""
    shown = best_variants(summary)
    return list(shown.groupby(["learner", "method", "variant"], sort=False).groups)


PREDICATE_COLOURS = {"literal": "tab:purple", "authors_code": "tab:brown"}


def _colour(method, variant, noisy_variants):
    if method == "prediction" and variant in PREDICATE_COLOURS:
        return PREDICATE_COLOURS[variant]
    if method in RATE_METHODS:
        i = noisy_variants.index(variant)
        return plt.cm.viridis(i / max(len(noisy_variants) - 1, 1) * 0.85)
    return METHOD_STYLE[method][1]


def _line(method) -> str:
    """No transfer dashed, prediction's controls dash-dotted, the methods solid."""
    return "--" if method == "no_transfer" else "-." if method in CONTROLS else "-"


FEW_SEEDS = 10            # fewer seeds than this: the figure says its bands are rough
SAME_CURVE_TOLERANCE = 0.005  # closer than this share of a panel's height: one line hides the other


def figure_title(config) -> str:
    """The figure's subject (its config's title) and the environment actually used, as its
    domain names the tasks (envs/: task_names; ``TASK_WORD``, e.g. "map")."""
    env = config["env"]
    if env.get("family") == "network":
        net = env["network"]
        where = f"{net['nodes']} nodes, degree {net['degree']}, network seed {net['seed']}"
    else:
        env_cfg = OmegaConf.create(env)
        domain = envs.load(env_cfg)
        train, test = domain.task_names(env_cfg)
        what = envs.member(domain, "TASK_WORD")
        where = f"test {what} {Path(test).name} (trained in {Path(train).name})"
    return f"{config['figure']['title']}, {where}"


def _close(a, b, span) -> bool:
    return float((a - b).abs().max()) <= SAME_CURVE_TOLERANCE * span


def coinciding_labels(shown, means, zoom_end, compared=False) -> dict:
    """Legend labels; a curve within SAME_CURVE_TOLERANCE of the panel's height of one drawn
    before it (so hidden under its line) says so: throughout, or at the full panel's scale only
    (then the zoom tells them apart)."""
    def span(curves):
        return max(float(m.max()) for m in curves) - min(float(m.min()) for m in curves) + 1e-9
    zoomed = {k: m[m.index <= zoom_end] for k, m in means.items()}
    full_span, zoom_span = span(means.values()), span(zoomed.values())
    labels = {}
    for k, key in enumerate(shown):
        label = condition_label(*key, compared)
        for other in shown[:k]:
            if _close(means[key], means[other], full_span):
                where = ("drawn under it" if _close(zoomed[key], zoomed[other], zoom_span)
                         else "at this scale; see the zoom")
                label += f" (≈ {labels[other]}, {where})"
                break
        labels[key] = label
    return labels


LATE = 0.9  # a minimum in the run's last tenth: the curve has not turned (yet)


def _zoom_end(mean_curves, T) -> tuple:
    """(last step of the early-phase panel, how many curves it leaves out). The panel ends a
    quarter past the latest minimum of the plotted mean curves (at least 1% of the run), so
    every cost of learning is in it; curves whose minimum is in the run's last tenth (they have
    not turned) would make it the whole run, so they are left to the full panel and counted."""
    minima = [float(m.idxmin()) for m in mean_curves]
    turned = [t for t in minima if t <= LATE * T]
    if not turned:
        return float(T), 0
    return float(min(T, max(1.25 * max(turned), T / 100))), len(minima) - len(turned)


def _band(ax, table, n_boot, colour, x_scale=1.0, **line) -> None:
    """A seed x step table's mean over seeds as a line (``line``: its style and label) with its
    95% bootstrap band."""
    mean, lo, hi = bootstrap_mean_ci(table.to_numpy(), n_boot, BOOTSTRAP_SEED)
    x = table.columns.to_numpy() * x_scale
    ax.plot(x, mean, color=colour, **line)
    ax.fill_between(x, lo, hi, color=colour, alpha=0.2, lw=0)


def draw_figure(results_dir, figure: str) -> None:
    directory = store.runs_dir(results_dir, figure)
    summary = store.load_summary(directory)
    if summary.empty:
        print(f"[{figure}] no stored runs to draw", file=sys.stderr)
        return
    curves = store.load_curves(directory)
    config = store.manifest_config(directory)
    T = int(config["run"]["steps"])
    # the robot's curves are read in simulated seconds: x = step * seconds per action
    x_per_step = float(config["figure"].get("x_per_step", 1.0))
    x_label = config["figure"].get("x_label", "steps in the test environment")
    n = int(config["run"]["curve_points"])
    full_grid = np.unique(np.linspace(0, T, n + 1).round().astype(int))
    early_grid = np.unique(np.linspace(0, max(T // 10, 1), n + 1).round().astype(int))
    both_grids = np.union1d(full_grid, early_grid)  # steps every stored run has
    draw = _conditions_to_draw(summary)
    learners = list(dict.fromkeys(c[0] for c in draw))
    noisy = sorted({v for _, m, v in draw if m in RATE_METHODS},
                   key=error_rate_of)
    # the network's right-hand panel: each method's gap to the optimal policy over time
    gap = "greedy_reward_per_step" in curves and curves.greedy_reward_per_step.notna().any()
    compared = predicates_compared(summary)
    fig, axes = plt.subplots(len(learners), 2, figsize=(12, 3.8 * len(learners)),
                             squeeze=False)
    for row, learner in enumerate(learners):
        ax_full, ax_early = axes[row]
        shown = [(m, v) for lrn, m, v in draw if lrn == learner]
        runs = {(m, v): curves[(curves.learner == learner) & (curves.method == m)
                               & (curves.variant == v)] for m, v in shown}
        means = {k: c[c.step.isin(both_grids)].pivot_table(
            index="seed", columns="step", values="cumulative_reward").mean() for k, c in
            runs.items()}
        zoom_end, late = _zoom_end(means.values(), T)
        zoom_grid = both_grids[both_grids <= zoom_end]
        labels = coinciding_labels(shown, means, zoom_end, compared)
        for method, variant in shown:
            c = runs[(method, variant)]
            colour = _colour(method, variant, noisy)
            s = summary[(summary.learner == learner) & (summary.method == method)
                        & (summary.variant == variant)]
            panels = [(ax_full, full_grid, "cumulative_reward")]
            if gap:
                c = c.assign(gap=c.seed.map(s.set_index("seed").optimal_reward_per_step)
                             - c.greedy_reward_per_step)
                panels.append((ax_early, c.step[c.gap.notna()].unique(), "gap"))
            else:
                panels.append((ax_early, zoom_grid, "cumulative_reward"))
            for ax, steps, column in panels:
                sel = c[c.step.isin(steps)].pivot_table(index="seed", columns="step",
                                                        values=column)
                dashed = method == "no_transfer"  # drawn on top, so a method equal to it shows
                _band(ax, sel, config["run"]["bootstrap"], colour, x_per_step, lw=1.4,
                      label=labels[(method, variant)], ls=_line(method),
                      zorder=3 if dashed else 2)
        if not gap:
            ax_early.set_xlim(0, zoom_end * x_per_step)
            in_zoom = [m[m.index <= zoom_end] for m in means.values()]
            lo_y = min(float(m.min()) for m in in_zoom)
            hi_y = max(float(m.max()) for m in in_zoom)
            pad = 0.08 * (hi_y - lo_y + 1e-9)
            ax_early.set_ylim(lo_y - pad, hi_y + pad)
        ax_full.set_title(f"{LEARNER_NAMES.get(learner, learner)}")
        ax_early.set_title(
            "gap to the optimal policy (value iteration)" if gap else
            "the whole run: every minimum (cost of learning) is in its last tenth"
            if zoom_end >= T and not late else
            "zoom to just past every curve's minimum (the cost of learning)" if not late else
            f"zoom past the minima (costs of learning) of the curves that turn;\n{late} "
            f"curve{'s' * (late != 1)} with {'their minima' if late != 1 else 'its minimum'} "
            "in the run's last tenth: see the left", fontsize=None if not late else 9)
        for ax in (ax_full, ax_early):
            if ax.get_xlim()[1] >= 20_000:  # 400,000 steps: 100k, 200k, ... (no overlap)
                ax.xaxis.set_major_formatter(FuncFormatter(
                    lambda x, _: f"{x / 1000:g}k" if x else "0"))
            ax.axhline(0, color="grey", lw=0.6, ls=":")
            ax.set_xlabel(x_label)
            ax.set_ylabel("cumulative reward")
            ax.grid(alpha=0.3)
        if gap:
            ax_early.set_ylabel("optimal - greedy policy's\nexpected reward per transmission")
        ax_full.legend(fontsize=7.5, loc="upper left")
    seeds = int(best_variants(summary).groupby(["learner", "method", "variant"]).size().min())
    fig.suptitle(f"{figure_title(config)} — mean and 95% bootstrap band over {seeds} "
                 f"seeds ({config['variant']['name']} variant)")
    fig.tight_layout()
    if seeds < FEW_SEEDS:
        fig.text(0.5, -0.01, f"Only {seeds} seed{'s' * (seeds != 1)} per condition: the bands "
                 "and the means are rough (the paper's figures here use 20).", ha="center",
                 va="top", color="tab:red", fontsize=10)
    _save(fig, results_dir, figure)


def draw_policy_gap(results_dir, figure: str) -> None:
    """<figure>_policy_gap: per learner, each shown condition's policy gap (the optimal less its
    greedy policy's reward per step, envs/grid/domain.py) at the run's checkpoints, mean and
    95% band, and epsilon; nothing for runs without checkpoints."""
    directory = store.runs_dir(results_dir, figure)
    summary = store.load_summary(directory)
    if "final_policy_gap" not in summary or summary.final_policy_gap.isna().all():
        return
    curves = store.load_curves(directory)
    config = store.manifest_config(directory)
    draw = _conditions_to_draw(summary)
    learners = list(dict.fromkeys(c[0] for c in draw))
    noisy = sorted({v for _, m, v in draw if m in RATE_METHODS}, key=error_rate_of)
    compared = predicates_compared(summary)
    fig, axes = plt.subplots(1, len(learners), figsize=(6 * len(learners), 4), squeeze=False)
    # optimal less random policy's reward per step: the gap of a policy no better than chance
    highest = float(summary.epsilon_tolerance.max() / config["run"]["epsilon_optimal"])
    for ax, learner in zip(axes[0], learners):
        for _, method, variant in [c for c in draw if c[0] == learner]:
            c = curves[(curves.learner == learner) & (curves.method == method)
                       & (curves.variant == variant) & curves.policy_gap.notna()]
            sel = c.pivot_table(index="seed", columns="step", values="policy_gap")
            _band(ax, sel, config["run"]["bootstrap"], _colour(method, variant, noisy), lw=1.4,
                  label=condition_label(method, variant, compared), ls=_line(method))
        epsilon = float(summary[summary.learner == learner].epsilon_tolerance.mean())
        ax.axhline(epsilon, color="black", lw=0.8, ls=":",
                   label=f"epsilon ({config['run']['epsilon_optimal']:.0%} of optimal - random)")
        ax.set_yscale("symlog", linthresh=epsilon)
        ax.set_ylim(top=max(ax.get_ylim()[1], 2 * highest))
        ax.set_title(LEARNER_NAMES.get(learner, learner))
        ax.set_xlabel("steps in the test environment")
        ax.set_ylabel("optimal - greedy policy's reward per step")
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1000:g}k" if x else "0"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7.5, loc="lower left")
    seeds = int(best_variants(summary).groupby(["learner", "method", "variant"]).size().min())
    fig.suptitle(f"{figure_title(config)} — the greedy policy's gap to the optimum, mean and "
                 f"95% bootstrap band over {seeds} seeds", fontsize=10)
    fig.tight_layout()
    _save(fig, results_dir, f"{figure}_policy_gap")


def draw_authors_csharp(results_dir, figure: str) -> None:
    """<figure>_vs_csharp: per learner, the project's mean cumulative reward and 95% band for
    each condition, and the authors' C# runs' summary points (mean ± s.d. over their seeds)
    on top: the minimum (the cost of learning) at its step, the first step back at 0, and the
    final reward. Log steps, so that the early minima and the last step both show."""
    directory = store.runs_dir(results_dir, figure)
    config = store.manifest_config(directory)
    if config["variant"]["name"] != authors.VARIANT:
        return  # the authors' runs are the reference of their variant alone
    test_map = authors.reference_map(config["env"]["test_map"])
    if test_map is None:
        print(f"[{figure}] no run of the authors' program in {config['env']['test_map']} to "
              "draw beside it", file=sys.stderr)
        return
    reference = authors.load_reference(authors.reference_path(test_map))
    curves = store.load_curves(directory)
    T = int(config["run"]["steps"])
    learners = list(dict.fromkeys(reference.learner))
    fig, axes = plt.subplots(1, len(learners), figsize=(6.5 * len(learners), 4.6),
                             squeeze=False)
    for ax, learner in zip(axes[0], learners):
        for method in authors.METHODS:
            name, colour = METHOD_STYLE[method]
            c = curves[(curves.learner == learner) & (curves.method == method) & (curves.step > 0)]
            if c.empty:
                continue
            sel = c.pivot_table(index="seed", columns="step", values="cumulative_reward")
            sel = sel.loc[:, sel.notna().all()]  # the steps every run stored
            _band(ax, sel, config["run"]["bootstrap"], colour, lw=1.4,
                  label=f"{name}: project authors_code ({len(sel)} seeds)")
            theirs = reference[(reference.learner == learner) & (reference.method == method)]
            zero = theirs.zero_crossing_step.dropna()
            points = [(theirs.step_of_minimum.mean(), theirs.step_of_minimum.std(),
                       theirs.cost_of_learning.mean(), theirs.cost_of_learning.std()),
                      (zero.mean(), zero.std(), 0.0, 0.0),
                      (T, 0.0, theirs.final_cumulative_reward.mean(),
                       theirs.final_cumulative_reward.std())]
            for i, (x, x_sd, y, y_sd) in enumerate(points):
                ax.errorbar(x, y, xerr=x_sd, yerr=y_sd,
                            fmt="D", ms=6, mfc="white", mec=colour, ecolor="black",
                            elinewidth=1, capsize=3, zorder=5,
                            label=f"{name}: authors' C# ({len(theirs)} "
                                  "seeds): minimum, back at 0, final" if i == 0 else None)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=100)
        ax.axhline(0, color="grey", lw=0.6, ls=":")
        ax.set_xlim(100, T * 1.3)
        ax.set_title(LEARNER_NAMES.get(learner, learner))
        ax.set_xlabel("steps in the test environment (log)")
        ax.set_ylabel("cumulative reward (symlog)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(f"{figure_title(config)}: project mean and 95% bootstrap band; the authors' "
                 "program's runs as mean ± s.d. (diamonds)", fontsize=10)
    fig.tight_layout()
    _save(fig, results_dir, f"{figure}_vs_csharp")


def draw_curves(results_dir, figure: str) -> None:
    """A curves figure's drawings from its stored runs: the curves, the policy gap, and for
    the authors' conditions their C# runs beside ours."""
    draw_figure(results_dir, figure)
    draw_policy_gap(results_dir, figure)
    if figure.startswith(authors.FIGURE):
        draw_authors_csharp(results_dir, figure)


def _drawn(results_dir, figure: str, cwd: str) -> str:
    """draw_curves on a worker process, in the main process's current folder ``cwd`` (a
    worker's is where it started; ``results_dir`` may be relative): what it printed, for the
    main process to print."""
    out, started_in = io.StringIO(), os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out):
            draw_curves(results_dir, figure)
    finally:
        os.chdir(started_in)
    return out.getvalue()


def draw_curves_of(parts, jobs: int) -> None:
    """draw_curves of each (results folder, figure) of ``parts``, on ``jobs`` worker processes
    of this machine (loky's, the ones the runs used where they ran here: run/pool.py), their
    lines printed in the order of ``parts``. Each figure is its own files, drawn from stored
    runs alone, so where it is drawn changes no byte of it; drawing is most of a sweep's time
    after its runs, and one process would leave the other cores idle meanwhile."""
    parts = [(str(d), f) for d, f in parts]
    if jobs == 1 or len(parts) < 2:
        for d, f in parts:
            draw_curves(d, f)
        return
    from joblib import delayed

    from ..run import pool
    for text in pool.local(jobs)(delayed(_drawn)(d, f, os.getcwd()) for d, f in parts):
        print(text, end="", flush=True)


def draw_all(results_dir, table_only=False, jobs: int = -1) -> None:
    """summary.parquet again from the stored runs (store.write_summary: what the claims read),
    every stored figure (unless ``table_only``; on ``jobs`` processes, -1: every core) and
    results/summary.md."""
    store.write_summary(results_dir)
    if not table_only:
        draw_curves_of([(results_dir, f) for f in store.figures_stored(results_dir)], jobs)
    parts = [tables.summary_table(results_dir), tables.optimality_table(results_dir),
             tables.gap_table(results_dir), tables.work_table(results_dir)]
    (Path(results_dir) / "summary.md").write_text("\n".join(p for p in parts if p))
    print(f"table -> {Path(results_dir) / 'summary.md'}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predtransfer.analysis.figures",
                                 description="Redraw every stored figure of a results folder "
                                             "and its summary.parquet and summary.md, without "
                                             "running anything.")
    ap.add_argument("results_dir", nargs="?", default="work",
                    help="the results folder (default: work; results/ is the showcase, which "
                         "make plots redraws)")
    ap.add_argument("--table-only", action="store_true", help="write summary.md only")
    args = ap.parse_args(argv)

    def body():
        store.check_results_dir(args.results_dir, "results folder")
        if not store.figures_stored(args.results_dir):
            raise InputError(args.results_dir, "no stored runs to draw (run a figure first, "
                             "e.g. python -m predtransfer figure=fig3 "
                             f"run.results_dir={args.results_dir})")
        with store.locked(args.results_dir, "plots"):
            draw_all(args.results_dir, table_only=args.table_only)

    return exit_status("predtransfer.analysis.figures", body)


if __name__ == "__main__":
    sys.exit(main())
