"""Studies of kind ``readings``: the paper's grid claims under each reading of its open choices.

The spec (experiments/NAME.yaml):
- ``question``: the question, one sentence (EXPERIMENTS.md shows it);
- ``figures``: the paper figures whose runs it needs (fig3, ...), from the paper variant;
- ``overrides``: Hydra overrides every run of the study shares (e.g. run.seeds=10);
- ``readings``: name -> overrides, each changing one open choice from the paper variant
  (``paper: []`` is the variant itself).
Every reading's runs of a figure share one runs folder, <root>/<study>/runs/<figure>/: a run
that a reading does not change (no transfer under a predicate reading) has the same id
(run/conditions.py hashes only the parameters that shape a run) and is run once. For each
reading the grid claims (analysis/claims.py: G1-G3 on Figs. 3-5, E1-E3 on Fig. 6) are
checked; the study writes <root>/<study>/verdicts.json, its verdict-matrix figure (PNG and
PDF), and a Markdown report, <root>/<study>/READINGS.md (results/experiments/readings/ for
``make experiments``).
"""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from ..analysis import claims, statistics  # noqa: E402
from ..analysis.tables import markdown_table  # noqa: E402
from ..run import runner, store  # noqa: E402
from ..run.conditions import PREDICTION_METHODS  # noqa: E402
from ..run.config import composing  # noqa: E402
from .common import (SHORT, compose_checked, lengths, need_keys, plain,  # noqa: E402
                     report_path, save_figure, spec_file, with_lengths, write_index_entry,
                     write_record)


def check_spec(spec) -> None:
    need_keys(spec, ("question", "figures", "readings"), spec_file(spec.name))


def run(spec, root, extra) -> Path:
    """Run a readings study (what is not stored yet) and write its record; returns its folder.
    Every config is composed and checked before the first run."""
    check_spec(spec)
    out_dir = Path(root) / spec.name
    cfgs = {}
    with composing() as compose:
        for reading, changes in spec.readings.items():
            for figure in spec.figures:
                overrides = [f"figure={figure}", *spec.overrides, *changes, *extra,
                             f"run.results_dir={out_dir}"]
                cfgs[reading, figure] = compose_checked(compose, overrides,
                                                        f"study {spec.name}, reading {reading}")
    with store.locked(out_dir, f"experiment={spec.name}"):
        ids = runner.run_figures(list(cfgs.values()), spec.name)  # every part: one stream
        parts = [{"reading": reading, "figure": figure, "run_ids": run_ids, "run": lengths(cfg)}
                 for ((reading, figure), cfg), run_ids in zip(cfgs.items(), ids)]
        write_record(out_dir, {"name": spec.name, "kind": "readings", "spec": plain(spec),
                               "root": str(root), "n_seeds": int(next(iter(cfgs.values())).run.seeds),
                               "min_seeds": int(next(iter(cfgs.values())).run.min_seeds),
                               "parts": parts})
    return out_dir


def report(record, out_dir) -> dict:
    """The verdicts of every reading, their matrix figure, the report and the index entry,
    from the study's record and stored runs; returns the verdicts."""
    spec, name = OmegaConf.create(record["spec"]), record["name"]
    rows = {reading: [] for reading in spec.readings}
    for part in record["parts"]:
        rows[part["reading"]] += with_lengths(store.summary_records(
            store.runs_dir(out_dir, part["figure"]), part["run_ids"]), part)
    least = record.get("min_seeds", statistics.MIN_SEEDS)
    verdicts = {reading: claims.correct(  # Holm within each claim's family, as CLAIMS.md
        claims.grid_claims(pd.DataFrame(r), least) + claims.error_claims(pd.DataFrame(r), least))
        for reading, r in rows.items()}
    (out_dir / "verdicts.json").write_text(json.dumps(verdicts, indent=1))
    n_seeds = record["n_seeds"]
    draw_matrix(verdicts, spec, out_dir / "verdicts", n_seeds)
    idle = degenerate(rows)
    path = report_path(out_dir, name)
    path.write_text(markdown(name, spec, verdicts, n_seeds, out_dir / "verdicts.png",
                             path.parent, idle))
    write_index_entry(out_dir, {
        "question": spec.question,
        "setup": f"figures {', '.join(spec.figures)}; {len(verdicts)} readings; "
                 f"overrides {' '.join(spec.overrides)}",
        "figure": "verdicts.png",
        "verdict": " ".join(verdict_sentences(verdicts, idle))})
    print(f"[{name}] -> {path}, {out_dir / 'verdicts.png'}")
    return verdicts


def verdict_sentences(verdicts: dict, idle: set) -> list:
    """The study's answer in three sentences, from its verdicts: how many claim cells keep
    one verdict under every reading (and under every reading that uses prediction there),
    which reading moves most verdicts by its own effect, and how many of the rest are
    seed-unstable."""
    counts, first = robustness(verdicts, idle), next(iter(verdicts))
    rows = _moved(verdicts, idle)
    out = [f"{counts['robust']} of {counts['cells']} claim cells keep one verdict under every "
           f"reading, {counts['robust_used']} under every reading that uses prediction there "
           "(a reading whose prediction runs made no prediction left out where it did not)."]
    if rows:
        top = max(rows, key=lambda r: len(r["effect"]))
        out.append(f"The reading that moves most verdicts by its own effect is {top['reading']} "
                   f"({len(top['effect'])}: {_named(top['effect'])})." if top["effect"] else
                   "No reading moves a verdict by its own effect.")
    out.append(f"{counts['unstable']} of the cells that move are seed-unstable under {first} "
               "(its two halves of the seeds disagree), so their change is not the reading's.")
    return out


def _moved(verdicts: dict, idle: set) -> list:
    """Per reading after the first: the cells whose verdict differs from the first's, split
    into those where the reading is degenerate, those seed-unstable under the first reading,
    and the rest, the reading's effect."""
    table, readings_ = _lookup(verdicts), list(verdicts)
    unstable = set(robustness(verdicts, idle)["unstable_keys"])
    out = []
    for r in readings_[1:]:
        moved = [k for k in cells(verdicts)
                 if table[r][k]["verdict"] != table[readings_[0]][k]["verdict"]]
        idle_r = [k for k in moved if (r, k[1], k[3]) in idle]
        shaky = [k for k in moved if k not in idle_r and k in unstable]
        out.append({"reading": r, "moved": moved, "idle": idle_r, "unstable": shaky,
                    "effect": [k for k in moved if k not in idle_r and k not in shaky]})
    return out


def _named(keys) -> str:
    return ", ".join(f"{k[0]} {k[2]} {SHORT[k[3]]}" for k in keys) or "none"


def moved_table(verdicts: dict, idle: set) -> list:
    """Markdown: per reading, the verdicts it moves from the first reading's, and which."""
    return markdown_table(["reading", "verdicts moved", "of which the reading's effect",
                           "which", "degenerate there", "seed-unstable"],
                          [[r["reading"], len(r["moved"]), len(r["effect"]),
                            _named(r["effect"]), _named(r["idle"]), _named(r["unstable"])]
                           for r in _moved(verdicts, idle)])


def degenerate(rows: dict) -> set:
    """(reading, figure, learner) whose transfer by prediction never transferred: every one of
    its prediction runs made 0 predictions a step, so its runs are no transfer's and its
    verdicts say nothing about the reading's prediction (the literal predicate with Q-learning
    in test map 1: T_e never passes its threshold there)."""
    out = set()
    for reading, records in rows.items():
        df = pd.DataFrame(records)
        pred = df[df.method.isin(PREDICTION_METHODS)]
        for (figure, learner), g in pred.groupby(["figure", "learner"]):
            if (g.predictions_per_step.astype(float) == 0).all():
                out.add((reading, figure, learner))
    return out


def _counted(verdicts, idle, k) -> list:
    """The readings whose verdict of cell k counts: those that use prediction there."""
    return [r for r in verdicts if (r, k[1], k[3]) not in idle]


def robustness(verdicts: dict, idle: set) -> dict:
    """How many cells keep one verdict under every reading, under every reading that uses
    prediction there, and how many of the rest are seed-unstable under the first reading
    (its halves of the seeds disagree: a change there is not the reading's effect). A cell
    not run under any reading is not counted: one verdict there is no robustness."""
    table, first = _lookup(verdicts), next(iter(verdicts))
    keys = [k for k in cells(verdicts)
            if any(table[r][k]["verdict"] != statistics.NOT_RUN for r in verdicts)]
    one = [k for k in keys if len({table[r][k]["verdict"] for r in verdicts}) == 1]
    used = [k for k in keys
            if len({table[r][k]["verdict"] for r in _counted(verdicts, idle, k)}) <= 1]
    unstable = [k for k in keys if k not in used and table[first][k].get("seed_unstable")]
    return {"cells": len(keys), "robust": len(one), "robust_used": len(used),
            "unstable": len(unstable), "robust_keys": one, "used_keys": used,
            "unstable_keys": unstable}


def cells(verdicts: dict) -> list:
    """The claim cells, in order: (claim, figure, env, learner)."""
    first = next(iter(verdicts.values()))
    return [(c["claim"], c["figure"], c["env"], c["learner"]) for c in first]


def _lookup(verdicts):
    return {reading: {(c["claim"], c["figure"], c["env"], c["learner"]): c for c in cs}
            for reading, cs in verdicts.items()}


def _cell(c: dict) -> str:
    """A cell's verdict, the interval it turns on, and its Holm verdict where that differs."""
    if c["verdict"] == statistics.NOT_RUN:
        return f"not run ({', '.join(c['not_run'])})"
    d = claims.deciding(c)
    holm = c.get("verdict_holm", c["verdict"])
    return (f"{c['verdict']} [{d['ci_low']:,.0f}, {d['ci_high']:,.0f}]"
            + (f" (Holm: {holm})" if holm != c["verdict"] else ""))


def markdown(name, spec, verdicts, n_seeds, figure_path, base, idle=frozenset()) -> str:
    table = _lookup(verdicts)
    readings = list(verdicts)
    lines = [f"# Study `{name}`", "", f"**Question.** {spec.question}", "",
             f"**Verdict.** {' '.join(verdict_sentences(verdicts, idle))}", "",
             f"Written by `python -m predtransfer experiment={name}` (`make experiments`); "
             f"{n_seeds} seeds per condition; every run from the paper variant with one choice "
             "changed (the reading's overrides below). Verdict rule as in CLAIMS.md "
             "(predtransfer/analysis/claims.py): paired by seed, 95% bootstrap interval of the mean "
             "difference. Each cell: the verdict and the interval of the comparison it turns on "
             "(for a claim of several comparisons the one with the lowest interval; for G3, "
             "judged one-sided against its margin as in CLAIMS.md, the highest), and, where it "
             "differs, the verdict after "
             "the Holm-Bonferroni correction within the claim's family under that reading "
             "(CLAIMS.md's rule: claims.correct).", ""]
    lines += markdown_table(["reading", "overrides"],
                            [[r, " ".join(spec.readings[r]) or "(the paper variant)"]
                             for r in readings])
    lines += ["", f"![verdict matrix]({Path(figure_path).relative_to(base)})", ""]
    for claim in dict.fromkeys(c[0] for c in cells(verdicts)):
        keys = [k for k in cells(verdicts) if k[0] == claim]
        lines += [f"## {claim}: {claims.CLAIM_TEXT[claim]}", ""]
        lines += markdown_table(
            ["reading", *(f"{k[2]} {SHORT[k[3]]}" for k in keys)],
            [[r, *(_cell(table[r][k]) for k in keys)] for r in readings])
        lines.append("")
    counts = robustness(verdicts, idle)
    robust = counts["robust_keys"]
    unstable = set(counts["unstable_keys"])
    lines += ["## How many verdicts each reading moves", "",
              f"Of the {len(cells(verdicts))} claim cells, how many get a verdict other than "
              f"under {readings[0]}. A cell where the reading is degenerate (its prediction "
              "runs made no prediction: they are no transfer's runs) and a cell that is "
              f"seed-unstable under {readings[0]} (its two halves of the seeds disagree) are "
              "listed apart: neither change is the reading's effect.", ""]
    lines += moved_table(verdicts, idle)
    lines += ["", "## Robust and fragile", "",
              f"{counts['robust']} of {counts['cells']} claim cells have one verdict under "
              "every reading" + (": " + _named(robust) if robust else "") + "; "
              f"{counts['robust_used']} of {counts['cells']} under every reading that uses "
              "prediction in the cell; of the other cells, "
              f"{counts['unstable']} are seed-unstable under {readings[0]}.", ""]
    for k in cells(verdicts):
        if k in robust:
            continue
        base_v = table[readings[0]][k]["verdict"]
        moved = [f"{r} ({table[r][k]['verdict']}"
                 + (", degenerate)" if (r, k[1], k[3]) in idle else ")") for r in readings
                 if table[r][k]["verdict"] != base_v]
        lines.append(f"- {k[0]} {k[2]} {SHORT[k[3]]}: {base_v} under {readings[0]}"
                     + (" (seed-unstable)" if k in unstable else "")
                     + f"; differs under {', '.join(moved)}")
    lines.append("")
    return "\n".join(lines)




def draw_matrix(verdicts, spec, path_stem, n_seeds) -> None:
    table = _lookup(verdicts)
    readings, keys = list(verdicts), cells(verdicts)
    # grey for a cell without a verdict either way (inconclusive, or lacking the evidence)
    code = {statistics.REPRODUCED: 2, statistics.INCONCLUSIVE: 1, statistics.NOT_REPRODUCED: 0,
            statistics.TOO_FEW_SEEDS: 1, statistics.NO_EVIDENCE: 1, statistics.NOT_RUN: 1}
    text = {statistics.REPRODUCED: "yes", statistics.INCONCLUSIVE: "?",
            statistics.NOT_REPRODUCED: "no", statistics.TOO_FEW_SEEDS: "n<min",
            statistics.NO_EVIDENCE: "–", statistics.NOT_RUN: "not run"}
    shown = [[table[r][k]["verdict"] for r in readings] for k in keys]
    m = np.array([[code[v] for v in row] for row in shown])
    fig, ax = plt.subplots(figsize=(max(4.8, 1.0 + 0.75 * len(readings)),
                                    0.9 + 0.3 * len(keys)))
    ax.imshow(m, cmap=ListedColormap(["#d7301f", "#bdbdbd", "#31a354"]), vmin=0, vmax=2,
              aspect="auto")
    for i in range(len(keys)):
        for j in range(len(readings)):
            ax.text(j, i, text[shown[i][j]], ha="center", va="center",
                    fontsize=7, color="white" if m[i, j] != 1 else "black")
    ax.set_xticks(range(len(readings)), readings, rotation=40, ha="right", fontsize=8)
    ax.set_yticks(range(len(keys)), [f"{k[0]} {k[2]} {SHORT[k[3]]}" for k in keys], fontsize=8)
    ax.set_title(f"Claims under each reading, {n_seeds} seeds\n(green: reproduced, grey: "
                 "inconclusive or no verdict, red: not)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path_stem)
