"""Studies of kind ``tuning``: every method's own values, found with one budget per method on
held-out maps, for the tuned variant (conf/variant/tuned.yaml).

The spec (experiments/NAME.yaml):
- ``question``, ``figure`` (run on every pair), ``overrides`` (every run's), ``generate`` (the
  held-out train/test pairs, as a pairs study draws them: never the paper's maps);
- ``methods``: the methods tuned (compute_matched last: its budget is what transfer by
  prediction spends under prediction's tuned values, so it is tuned after prediction);
- ``space``: learner -> {key: [values]}, the grid every method of the learner tunes;
  ``method_space``: method -> {key: [values] | null}, a method's own keys beside them (null:
  a learner key the method does not read, e.g. abstract policy's own initial Q replaces the
  learner's);
- ``budget``: learner -> trials per method, the same for every method of the learner;
  ``sampler_seed``: the seed of the draw.
Each method's trials: first the paper's values (each key's value in the composed config, or
its first declared value where that is not among them), then the rest of the budget drawn
without replacement from the rest of its grid (numpy, seeded by the sampler seed, the
learner and the method): random search over a declared grid, so a method with more keys gets
no more trials. The objective is ``objective`` (a summary metric, higher better: the cost of
learning) averaged over every pair and seed; the best trial (the earliest on a tie, so the
paper's values win ties) is the method's tuned values. The report writes <folder>/tuned.yaml,
the tuned variant's file (make experiments copies it to conf/variant/tuned.yaml), and
<folder>/TUNING.md with every trial.
"""
import itertools
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from ..analysis.labels import LEARNER_NAMES  # noqa: E402
from ..analysis.tables import markdown_table  # noqa: E402
from ..errors import InputError  # noqa: E402
from ..learners import LEARNERS  # noqa: E402
from ..run import runner, store  # noqa: E402
from ..run.conditions import CONTROLS, FIGURE_METHODS, PER_METHOD_KEYS  # noqa: E402
from ..run.config import composing, validate  # noqa: E402
from .common import (SHORT, compose_checked, need_keys, plain, report_path,  # noqa: E402
                     save_figure, spec_file, write_index_entry, write_record)
from .pairs import study_pairs  # noqa: E402

TUNED_FILE = "tuned.yaml"
LAST = "compute_matched"  # tuned after prediction, against its tuned spending


# ---------------------------------------------------------------------------- the spec
def check_spec(spec) -> None:
    path = spec_file(spec.name)
    need_keys(spec, ("question", "figure", "generate", "methods", "space", "budget",
                     "sampler_seed", "objective"), path)
    for m in spec.methods:
        if m not in FIGURE_METHODS:
            raise InputError(path, f"methods: unknown method {m!r} "
                             f"(known: {', '.join(FIGURE_METHODS)})")
    if LAST in spec.methods and "prediction" not in spec.methods:
        raise InputError(path, f"methods: {LAST} is tuned against prediction's tuned values: "
                         "tune prediction too")
    for learner, space in spec.space.items():
        if learner not in LEARNERS:
            raise InputError(path, f"space: unknown learner {learner!r}")
        if spec.budget.get(learner) is None or int(spec.budget[learner]) < 1:
            raise InputError(path, f"budget.{learner}: give the trials per method (>= 1)")
        for where, keys in [(f"space.{learner}", space),
                            *((f"method_space.{m}", v) for m, v in
                              (spec.get("method_space") or {}).items())]:
            for k, values in keys.items():
                if not str(k).startswith(PER_METHOD_KEYS):
                    raise InputError(path, f"{where}: {k}: a learner.* or method.* key")
                if values is not None and not list(values):
                    raise InputError(path, f"{where}: {k}: give one value or more")


def grid(spec, learner: str, method: str) -> dict:
    """key -> declared values, the learner's grid with the method's own keys."""
    keys = {k: list(v) for k, v in plain(spec.space[learner]).items()}
    for k, v in (plain((spec.get("method_space") or {}).get(method)) or {}).items():
        if v is None:
            keys.pop(k, None)
        else:
            keys[k] = list(v)
    return keys


def _value(cfg, key):
    return plain(OmegaConf.select(cfg, key))


def trials(spec, learner: str, method: str, base_cfg) -> list:
    """The budget's trials of (learner, method), each {key: value}: the paper's values first
    (those of ``base_cfg``, a key's first declared value where its own is not declared), then
    the rest drawn without replacement from the rest of the grid."""
    keys = grid(spec, learner, method)
    paper = tuple(_value(base_cfg, k) if _value(base_cfg, k) in v else v[0]
                  for k, v in keys.items())
    rest = [p for p in itertools.product(*keys.values()) if p != paper]
    n = min(int(spec.budget[learner]) - 1, len(rest))
    rng = np.random.default_rng([int(spec.sampler_seed), list(LEARNERS).index(learner),
                                 FIGURE_METHODS.index(method)])
    drawn = sorted(rng.choice(len(rest), size=n, replace=False)) if n > 0 else []
    return [dict(zip(keys, p)) for p in [paper, *(rest[i] for i in drawn)]]


def overrides_of(trial: dict) -> list:
    """A trial as per_method overrides (key=value, the value in JSON, which YAML reads)."""
    return [f"{k}={json.dumps(v)}" for k, v in trial.items()]


# ------------------------------------------------------------------------------- running
def run(spec, root, extra) -> Path:
    """Run a tuning study (what is not stored yet) and write its record; returns its folder.
    Phase one: every method but compute_matched, trial k of each method in one figure run per
    pair and learner; phase two: compute_matched's trials, prediction at its tuned values."""
    check_spec(spec)
    name = spec.name
    out_dir = Path(root) / name
    pairs = study_pairs(spec, out_dir)
    first = [m for m in spec.methods if m != LAST]
    with composing() as compose:
        def config(pair, learner, methods, per_method, where):
            controls = [m for m in methods if m in CONTROLS]
            cfg = compose_checked(compose, [
                f"figure={spec.figure}", *spec.overrides, *pairs[pair], *extra,
                f"figure.learners=[{learner}]",
                f"figure.methods=[{','.join(m for m in methods if m not in CONTROLS)}]",
                f"figure.controls=[{','.join(controls)}]", f"figure.name={pair}",
                f"figure.title='Pair {pair}, tuning'", f"run.results_dir={out_dir}"], where)
            cfg.per_method = {learner: per_method}
            try:
                validate(cfg)
            except InputError as e:
                raise InputError(e.where, f"{e.problem} ({where})") from None
            return cfg

        base = config(next(iter(pairs)), next(iter(spec.space)), [], {}, f"study {name}")
        plan = {(learner, m): trials(spec, learner, m, base)
                for learner in spec.space for m in spec.methods}
        if LAST in spec.methods:  # its trials checked now, under prediction's paper values
            for learner in spec.space:
                if LEARNERS[learner].COMPUTE_MATCHED is None:
                    continue  # the learner is a control itself
                for k, trial in enumerate(plan[learner, LAST]):
                    config(next(iter(pairs)), learner, [LAST], {LAST: overrides_of(trial)},
                           f"study {name}, {learner} {LAST} trial {k}")
        phase_one = {}  # every config of phase one composed and checked before any run
        for learner in spec.space:
            for k in range(int(spec.budget[learner])):
                own = {m: overrides_of(plan[learner, m][k]) for m in first
                       if k < len(plan[learner, m])}
                if own:
                    for pair in pairs:
                        phase_one[pair, learner, k] = config(
                            pair, learner, list(own), own,
                            f"study {name}, pair {pair}, {learner} trial {k}")
        with store.locked(out_dir, f"experiment={name}"):
            ids = runner.run_figures(list(phase_one.values()), name)  # phase one: one stream
            parts = [{"pair": pair, "learner": learner, "trial": k,
                      "methods": list(cfg.per_method[learner]), "run_ids": run_ids}
                     for ((pair, learner, k), cfg), run_ids in zip(phase_one.items(), ids)]
            record = {"name": name, "kind": "tuning", "spec": plain(spec), "root": str(root),
                      "pairs": list(pairs), "trials": {f"{lr} {m}": t for (lr, m), t in
                                                       plan.items()},
                      "parts": parts}
            if LAST in spec.methods:
                picked = picks(record, out_dir)
                phase_two = {}  # its trials, prediction at its picked values: one stream
                for learner in spec.space:
                    if LEARNERS[learner].COMPUTE_MATCHED is None:
                        continue  # the learner is a control itself
                    pred = overrides_of(picked[learner, "prediction"]["values"])
                    for k, trial in enumerate(plan[learner, LAST]):
                        own = {"prediction": pred, LAST: overrides_of(trial)}
                        for pair in pairs:
                            phase_two[pair, learner, k] = config(
                                pair, learner, [LAST], own,
                                f"study {name}, pair {pair}, {learner} {LAST} {k}")
                ids = runner.run_figures(list(phase_two.values()), f"{name}, {LAST}")
                parts += [{"pair": pair, "learner": learner, "trial": k, "methods": [LAST],
                           "run_ids": run_ids}
                          for (pair, learner, k), run_ids in zip(phase_two, ids)]
            write_record(out_dir, record)
    return out_dir


# ------------------------------------------------------------------------------- judging
def trial_rows(record, out_dir) -> pd.DataFrame:
    """Every run's summary row, with its learner's trial index."""
    rows = []
    for part in record["parts"]:
        for row in store.summary_records(store.runs_dir(out_dir, part["pair"]),
                                         part["run_ids"]):
            if row["method"] in part["methods"]:
                rows.append({**row, "pair": part["pair"], "trial": part["trial"]})
    return pd.DataFrame(rows)


def scores(record, out_dir) -> pd.DataFrame:
    """Per (learner, method, trial): the objective and the final reward, means over pairs and
    seeds, with the number of runs."""
    spec = record["spec"]
    rows = trial_rows(record, out_dir)
    out = (rows.groupby(["learner", "method", "trial"])
           .agg(objective=(spec["objective"], "mean"),
                final_reward=("final_cumulative_reward", "mean"),
                runs=("seed", "size")).reset_index())
    return out


def picks(record, out_dir) -> dict:
    """(learner, method) -> {"trial", "values", "objective"}: the best trial, the earliest on
    a tie."""
    out, table = {}, scores(record, out_dir)
    for cell in record["trials"]:  # in the study's order: learner, then method
        learner, method = cell.split(" ")
        s = table[(table.learner == learner) & (table.method == method)]
        if not len(s):
            continue  # not run (compute_matched before its phase)
        best = s.sort_values(["objective", "trial"], ascending=[False, True]).iloc[0]
        k = int(best.trial)
        out[learner, method] = {"trial": k, "objective": float(best.objective),
                                "values": record["trials"][f"{learner} {method}"][k]}
    return out


def variant_text(record, picked: dict) -> str:
    """The tuned variant's file: the paper variant, each method under its tuned values."""
    per_method = {}
    for learner in record["spec"]["space"]:
        for method in record["spec"]["methods"]:
            if (learner, method) in picked:
                per_method.setdefault(learner, {})[method] = overrides_of(
                    picked[learner, method]["values"])
    body = OmegaConf.to_yaml(OmegaConf.create({
        "variant": {"name": "tuned"}, "method": {"abstract_policy": {"tuning_share": 0}},
        "per_method": per_method}))
    return ("# @package _global_\n"
            f"# Written by `python -m predtransfer experiment={record['name']}` "
            f"(results/experiments/{record['name']}/{record['name'].upper()}.md): the paper "
            "variant, each\n# (learner, method) under its values tuned on held-out generated "
            "maps with one budget per method;\n# abstract policy's tau is one of them (so no "
            "tuning seeds). make experiments copies it to\n# conf/variant/tuned.yaml; edit the "
            "study, not this file.\n" + body)


def report(record, out_dir) -> dict:
    """The trials' scores, the picks, tuned.yaml, the figure, the report and the index entry."""
    spec, name = OmegaConf.create(record["spec"]), record["name"]
    table = scores(record, out_dir)
    picked = picks(record, out_dir)
    (out_dir / TUNED_FILE).write_text(variant_text(record, picked))
    table.to_csv(out_dir / "trials.csv", index=False)
    draw(table, picked, out_dir / "tuning")
    path = report_path(out_dir, name)
    path.write_text(markdown(name, spec, record, table, picked))
    write_index_entry(out_dir, {
        "question": spec.question,
        "setup": f"{len(record['pairs'])} held-out generated pairs (seeds "
                 f"{record['pairs'][0]}-{record['pairs'][-1]}); "
                 + "; ".join(f"{lr}: {int(spec.budget[lr])} trials per method"
                             for lr in spec.space)
                 + f"; objective: mean {spec.objective}; overrides {' '.join(spec.overrides)}",
        "figure": "tuning.png",
        "verdict": " ".join(verdict_sentences(table, picked)),
        "table": picked_table(record, table, picked)})
    print(f"[{name}] -> {path}, {out_dir / TUNED_FILE}")
    return {"picks": {f"{lr} {m}": p for (lr, m), p in picked.items()}}


def _values_text(values: dict) -> str:
    return ", ".join(f"{k.split('.', 1)[1]}={v}" for k, v in values.items())


def verdict_sentences(table, picked) -> list:
    """The study's answer in two sentences, from its trials: how many (learner, method) are
    tuned away from the paper's values, and the largest and smallest gain of the tuned
    values' score over the paper's."""
    moved = [(k, p) for k, p in picked.items() if p["trial"] != 0]
    gain = {k: p["objective"] - _score(table, *k, 0) for k, p in moved}
    out = [f"{len(moved)} of {len(picked)} (learner, method) are tuned away from the paper's "
           "values on the held-out maps; the tuned variant's verdicts stand beside the paper's "
           "in results/CLAIMS.md."]
    if gain:
        hi, lo = max(gain, key=gain.get), min(gain, key=gain.get)
        out.append(f"The tuned values gain most for {SHORT[hi[0]]} {hi[1]} ({gain[hi]:+,.1f} "
                   f"in mean cost of learning) and least for {SHORT[lo[0]]} {lo[1]} "
                   f"({gain[lo]:+,.1f}).")
    return out


def picked_table(record, table, picked) -> list:
    """Markdown: each (learner, method)'s tuned values and score beside the paper's."""
    return markdown_table(
        ["learner", "method", "tuned values", "score", "paper's values", "paper's score"],
        [[lr, m, _values_text(p["values"]), f"{p['objective']:,.1f}",
          _values_text(record["trials"][f"{lr} {m}"][0]),
          f"{_score(table, lr, m, 0):,.1f}"] for (lr, m), p in picked.items()])


def markdown(name, spec, record, table, picked) -> str:
    lines = [f"# Study `{name}`", "", f"**Question.** {spec.question}", "",
             f"**Verdict.** {' '.join(verdict_sentences(table, picked))}", "",
             f"Written by `python -m predtransfer experiment={name}` (`make experiments`). "
             f"Each method of each learner gets the same number of trials "
             f"({', '.join(f'{lr}: {int(spec.budget[lr])}' for lr in spec.space)}): the "
             "paper's values first, the rest drawn without replacement from its declared grid "
             f"(experiments/{name}.yaml; sampler seed {spec.sampler_seed}). Every trial runs "
             f"on the {len(record['pairs'])} held-out generated train/test pairs "
             f"({', '.join(record['pairs'])}; never the paper's maps) with "
             f"{' '.join(spec.overrides)}; its score is the mean {spec.objective} over every "
             "pair and seed (higher is better); the best trial, the paper's on a tie, is the "
             f"method's tuned values ({TUNED_FILE}, the tuned variant). compute_matched is "
             "tuned after prediction, its budget measured on prediction at its tuned values.",
             "", "![trials](tuning.png)", "",
             "## The tuned values", ""]
    lines += picked_table(record, table, picked)
    lines += ["", "## Every trial", ""]
    for lr, m in picked:
        s = table[(table.learner == lr) & (table.method == m)]
        lines += [f"### {lr}, {m}", ""]
        lines += markdown_table(
            ["trial", "values", f"mean {spec.objective}", "mean final reward", "runs"],
            [[("**%d**" if int(r.trial) == picked[lr, m]["trial"] else "%d") % r.trial
              + (" (paper)" if int(r.trial) == 0 else ""),
              _values_text(record["trials"][f"{lr} {m}"][int(r.trial)]),
              f"{r.objective:,.1f}", f"{r.final_reward:,.0f}", int(r.runs)]
             for r in s.itertuples()])
        lines.append("")
    return "\n".join(lines)


def _score(table, learner, method, trial) -> float:
    s = table[(table.learner == learner) & (table.method == method) & (table.trial == trial)]
    return float(s.objective.iloc[0]) if len(s) else float("nan")


SHOWN = {"no_transfer": "no transfer", "shared_features": "shared\nfeatures",
         "abstract_policy": "abstract\npolicy", "prediction": "prediction",
         "prediction_scratch": "scratch", "compute_matched": "compute-\nmatched"}


def draw(table, picked, path_stem) -> None:
    """Per learner: each method's trials' scores (dots), the paper's values (a ring) and the
    pick (a star), on a symmetric log axis (one trial may cost a hundred times another)."""
    learners = list(dict.fromkeys(lr for lr, _ in picked))
    fig, axes = plt.subplots(1, len(learners), figsize=(5.2 * len(learners), 3.6),
                             squeeze=False)
    for ax, lr in zip(axes[0], learners):
        s = table[table.learner == lr]
        methods = [m for learner, m in picked if learner == lr]
        for i, m in enumerate(methods):
            t = s[s.method == m]
            ax.scatter(np.full(len(t), i), t.objective, s=14, color="0.5", zorder=2)
            ax.scatter([i], [_score(table, lr, m, 0)], s=70, facecolors="none",
                       edgecolors="C0", zorder=3, label="paper's values" if i == 0 else None)
            ax.scatter([i], [picked[lr, m]["objective"]], s=90, marker="*", color="C3",
                       zorder=4, label="tuned" if i == 0 else None)
        ax.set_xticks(range(len(methods)), [SHOWN.get(m, m) for m in methods], fontsize=7)
        ax.set_yscale("symlog", linthresh=10)
        ax.set_ylim(top=0)  # a cost of learning is at most 0
        ax.set_ylabel("mean cost of learning (held-out maps)")
        ax.set_title(LEARNER_NAMES[lr], fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path_stem)
