"""Studies of kind ``sweep``: readings of the knowledge transfer predicate compared with no
transfer, part by part, at every variant of each part's transfer method (an error rate, say).

The spec (experiments/NAME.yaml):
- ``question``, ``overrides`` as in every study (study.py);
- ``predicates``: the readings of the predicate compared (methods.PREDICATES), each run with
  ``method.prediction.predicate=P``; ``readings`` (optional): further readings by name, each
  its overrides (``prior: [method.prediction.prior=pseudo_counts]``). Below, "reading" is
  either (the summary's ``predicate`` column names it);
- ``parts``: name -> {figure, overrides, axis}: a figure whose runs are made under each
  reading; its no-transfer runs read no predicate, so they have one id and run once.
  ``axis`` names what the variants sweep (the x axis);
- ``pairs_studies`` (optional): pairs studies (pairs.py) run first, whose comparisons the
  targets may read, and ``pairs_readings``: study -> {reading: that study's name for it};
- ``targets``: name -> a stated target, each of one kind (``TARGET_KINDS``), checked and
  reported met or not, with its numbers: for its ``predicate`` alone, or, without one, for
  each reading of ``judged`` (every reading, if not given) other than the reading it is
  measured against (``of``, ``than``).

Every comparison is paired by seed with the 95% bootstrap interval of the mean difference
(statistics.paired), signed so that a positive difference is better for the transfer method: a
higher cost of learning (it is the negative area of the cumulative reward below 0) and final
cumulative reward, an earlier convergence.
"""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402

from ..analysis import statistics  # noqa: E402
from ..analysis.labels import METHOD_STYLE  # noqa: E402
from ..analysis.figures import PREDICATE_COLOURS  # noqa: E402
from ..analysis.statistics import bootstrap_mean_ci  # noqa: E402
from ..analysis.tables import markdown_table  # noqa: E402
from ..core.predicates import PREDICATES  # noqa: E402
from ..errors import InputError  # noqa: E402
from ..run import runner, store  # noqa: E402
from ..run.conditions import error_rate_of  # noqa: E402
from ..run.config import composing  # noqa: E402
from . import pairs  # noqa: E402
from .common import (SHORT, compose_checked, lengths, load_record, need_keys,  # noqa: E402
                     plain, report_path, save_figure, spec_file, with_lengths,
                     write_index_entry, write_record)

METRICS = {  # metric -> positive means better for transfer: (transfer - none) or (none - transfer)
    "cost_of_learning": +1, "convergence_step": -1, "final_cumulative_reward": +1}
METRIC_TEXT = {"cost_of_learning": "cost of learning", "convergence_step": "convergence (steps sooner)",
               "final_cumulative_reward": "final cumulative reward"}
TARGET_KINDS = ("not_worse", "keeps", "at_least", "pairs_share", "pairs_not_worse")
PAIRS_KINDS = ("pairs_share", "pairs_not_worse")
NOT_RUN = statistics.NOT_RUN  # a target's reading without runs in a pairs study it reads
BASELINE = "no_transfer"


# ---------------------------------------------------------------------------- the spec
def readings(spec) -> dict:
    """Every reading of the study, by name: its overrides."""
    return {**{p: [f"method.prediction.predicate={p}"] for p in spec.predicates},
            **{name: list(o) for name, o in (spec.get("readings") or {}).items()}}


def judged(spec, t) -> list:
    """The readings target t is checked for."""
    if t.get("predicate"):
        return [t.predicate]
    against = {t.get("of"), t.get("than")}
    return [r for r in (spec.get("judged") or readings(spec)) if r not in against]


def check_spec(spec) -> None:
    path = spec_file(spec.name)
    need_keys(spec, ("question", "predicates", "parts", "targets"), path)
    studies = spec.get("pairs_studies") or []
    for r in spec.get("judged") or []:
        if r not in readings(spec):
            raise InputError(path, f"judged: {r!r} is not one of the study's readings")
    for part, p in spec.parts.items():
        if "figure" not in p:
            raise InputError(path, f"part {part} lacks 'figure'")
    for t, c in spec.targets.items():
        if c.get("kind") not in TARGET_KINDS:
            raise InputError(path, f"target {t}: kind must be one of {', '.join(TARGET_KINDS)}")
        need = {"pairs_share": ("study", "claim", "share"),
                "pairs_not_worse": ("studies", "claim")}.get(c.kind, ("metric", "parts"))
        for k in ("text",) + need:
            if k not in c:
                raise InputError(path, f"target {t} lacks {k!r}")
        for study in [c.study] if c.kind == "pairs_share" else c.get("studies", []):
            if study not in studies:
                raise InputError(path, f"target {t}: study {study!r} is not among "
                                 "'pairs_studies'")
        for part in c.get("parts", []):
            if part not in spec.parts:
                raise InputError(path, f"target {t}: unknown part {part!r}")


# ------------------------------------------------------------------------------- running
def run(spec, root, extra) -> Path:
    """Run a targets study (what is not stored yet: its parts under each predicate, and the
    pairs studies it names, each a study of its own) and write its record; returns its folder.
    Every config is composed and checked before the first run."""
    check_spec(spec)
    name = spec.name
    out_dir = Path(root) / name
    cfgs, studies = {}, {}
    with composing() as compose:
        for part, p in spec.parts.items():
            for reading, changes in readings(spec).items():
                overrides = [f"figure={p.figure}", *spec.overrides, *p.get("overrides", []),
                             *changes, *extra, f"run.results_dir={out_dir}"]
                cfgs[part, reading] = compose_checked(
                    compose, overrides, f"study {name}, part {part}, reading {reading}")
        for study in spec.get("pairs_studies") or []:
            studies[study] = compose_checked(compose, [f"experiment={study}", *extra],
                                             f"study {name}, its pairs study {study}").study
    for study, study_spec in studies.items():  # each a study of its own, with its own report
        pairs.run(study_spec, root, extra)
    with store.locked(out_dir, f"experiment={name}"):
        ids = runner.run_figures(list(cfgs.values()), name)  # every part: one stream
        parts = [{"part": part, "predicate": reading, "figure": cfg.figure.name,
                  "run_ids": run_ids, "run": lengths(cfg)}
                 for ((part, reading), cfg), run_ids in zip(cfgs.items(), ids)]
        write_record(out_dir, {"name": name, "kind": "targets", "spec": plain(spec),
                               "root": str(root), "parts": parts,
                               "min_seeds": int(next(iter(cfgs.values())).run.min_seeds),
                               "pairs_studies": list(studies)})
    return out_dir


def report(record, out_dir) -> dict:
    """The comparisons with no transfer and the targets' verdicts (comparisons.json,
    summary.parquet), a figure per part, the report and the index entry, from the study's
    record and stored runs (the pairs studies it names are reported first, from theirs);
    returns the comparisons and the targets."""
    spec, name, root = OmegaConf.create(record["spec"]), record["name"], record["root"]
    pairs_records = {}
    for study in record["pairs_studies"]:
        folder = Path(root) / study
        pairs_records[study] = pairs.report(load_record(folder), folder)
    rows = []
    for part in record["parts"]:
        rows += [{**row, "part": part["part"], "predicate": part["predicate"]}
                 for row in with_lengths(store.summary_records(
                     store.runs_dir(out_dir, part["figure"]), part["run_ids"]), part)]
    summary = pd.DataFrame(rows)
    least = record.get("min_seeds", statistics.MIN_SEEDS)
    store.write_summary_files(summary, out_dir)
    comparisons = compare(summary, least)
    targets = check_targets(spec, comparisons, summary, pairs_records, least)
    judged = {"comparisons": comparisons, "targets": targets}
    (out_dir / "comparisons.json").write_text(json.dumps(judged, indent=1))
    for part in spec.parts:
        draw_part(comparisons, part, spec.parts[part], list(readings(spec)), out_dir / part)
    path = report_path(out_dir, name)
    path.write_text(markdown(name, spec, summary, judged, out_dir, path.parent))
    write_index_entry(out_dir, {
        "question": spec.question,
        "setup": f"parts {', '.join(spec.parts)}; readings {', '.join(readings(spec))}; "
                 f"overrides {' '.join(spec.overrides)}",
        "figure": f"{next(iter(spec.parts))}.png",
        "verdict": " ".join(verdict_sentences(targets)),
        "table": targets_table(targets)})
    print(f"[{name}] -> {path}")
    return judged


# ------------------------------------------------------------------------- comparisons
def _x(variant: str) -> float:
    """A variant's place on the part's axis: its rate in percent, or 0 for a single one."""
    return error_rate_of(variant) if str(variant).startswith("p=") else 0.0


def compare(summary: pd.DataFrame, min_seeds: int = statistics.MIN_SEEDS) -> list:
    """For each part, predicate, learner and transfer variant: each metric's paired
    difference with no transfer (positive: better), and the used predictions' accuracy."""
    out = []
    for (part, predicate, learner), s in summary.groupby(["part", "predicate", "learner"],
                                                          sort=False):
        none = {"method": BASELINE}
        for (method, variant), t in s[s.method != BASELINE].groupby(["method", "variant"],
                                                                     sort=False):
            cond = {"method": method, "variant": variant}
            row = {"part": part, "predicate": predicate, "learner": learner, "method": method,
                   "variant": variant, "x": _x(variant), "env": s.env.iloc[0]}
            for metric, sign in METRICS.items():
                a, b = (cond, none) if sign > 0 else (none, cond)
                row[metric] = statistics.paired(s, a, b, metric, min_seeds=min_seeds)
            acc = t.prediction_accuracy.dropna().to_numpy(float)
            if len(acc):
                mean, lo, hi = bootstrap_mean_ci(acc, statistics.N_BOOT, statistics.SEED)
                row["accuracy"] = {"mean": float(mean), "ci_low": float(lo), "ci_high": float(hi),
                                   "n_seeds": int(len(acc))}
            row["predictions_per_step"] = float(t.predictions_per_step.mean())
            if "contradictions" in t and t.contradictions.notna().any():  # (kwik known-ness)
                row["contradictions"] = float(t.contradictions.mean())
            out.append(row)
    return out


def _rows(comparisons, target):
    return [c for c in comparisons if c["predicate"] == target.predicate
            and c["part"] in target.parts]


def _against(summary, c, other, metric, min_seeds) -> dict:
    """statistics.paired of comparison c's transfer runs against the same runs under predicate
    ``other`` (a prediction run's variant is its predicate's name), positive: better."""
    s = summary[(summary.part == c["part"]) & (summary.learner == c["learner"])
                & (summary.method == c["method"])]
    mine = s[(s.predicate == c["predicate"]) & (s.variant == c["variant"])].assign(side="a")
    theirs = s[(s.predicate == other) & ((s.variant == c["variant"]) | _named_variant(
        s.variant, c["variant"]))].assign(side="b")
    a, b = ({"side": "a"}, {"side": "b"}) if METRICS[metric] > 0 else ({"side": "b"}, {"side": "a"})
    return statistics.paired(pd.concat([mine, theirs]), a, b, metric, min_seeds=min_seeds)


def _named_variant(variants, variant):
    """Where a prediction run's variant names its predicate (one variant per reading), the
    other reading's run of the same method, whatever its predicate."""
    return variants.isin(list(PREDICATES)) & (variant in PREDICATES)


def check_targets(spec, comparisons, summary, pairs_records,
                  min_seeds: int = statistics.MIN_SEEDS) -> list:
    """Every target for each reading it is checked for (judged), each with its ``reading``:
    a pairs study's target reads the study's runs under that reading (pairs_readings), and is
    not run where the study has none."""
    out = []
    for name, t in spec.targets.items():
        for reading in judged(spec, t):
            tr = OmegaConf.merge(t, {"predicate": reading})
            if t.kind in PAIRS_KINDS:
                studies = [t.study] if t.kind == "pairs_share" else list(t.studies)
                names = {st: (spec.get("pairs_readings") or {}).get(st, {}).get(reading)
                         for st in studies}
                if any(v is None for v in names.values()):
                    out.append({"target": name, "text": t.text, "kind": t.kind,
                                "reading": reading, "met": False, "met_holm": None,
                                "evidence": NOT_RUN})
                    continue
                tr = OmegaConf.merge(tr, {"reading": names[studies[0]], "readings": names})
            out.append({**check_target(name, tr, comparisons, summary, pairs_records,
                                       min_seeds), "reading": reading})
    return out


def check_target(name, t, comparisons, summary, pairs_records,
                 min_seeds: int = statistics.MIN_SEEDS) -> dict:
    """A target's verdict (met or not) and the numbers it rests on."""
    out = {"target": name, "text": t.text, "kind": t.kind}
    if t.kind == "pairs_share":
        cs = [c for c in pairs_records[t.study]["comparisons"]
              if (c["claim"], c["reading"]) == (t.claim, t.reading)]
        out["per_learner"] = {}
        for learner in dict.fromkeys(c["learner"] for c in cs):
            mine = [c for c in cs if c["learner"] == learner]
            n = sum(c["verdict"] == statistics.REPRODUCED for c in mine)
            n_holm = sum(c.get("verdict_holm") == statistics.REPRODUCED for c in mine)
            out["per_learner"][learner] = {"reproduced": n, "pairs": len(mine),
                                           "share": n / len(mine), "reproduced_holm": n_holm,
                                           "share_holm": n_holm / len(mine)}
        out = _met(out, [c["verdict"] for c in cs] or [NOT_RUN], bool(out["per_learner"]) and all(
            v["share"] >= t.share for v in out["per_learner"].values()))
        out["met_holm"] = (out["evidence"] is None and bool(out["per_learner"]) and all(
            v["share_holm"] >= t.share for v in out["per_learner"].values())
            if all("verdict_holm" in c for c in cs) else None)
        return out
    if t.kind == "pairs_not_worse":  # no pair significantly worse, in any study or learner
        out["per_learner"], verdicts = {}, []
        for study in t.studies:
            reading = (t.get("readings") or {}).get(study, t.get("reading"))
            cs = [c for c in pairs_records[study]["comparisons"]
                  if (c["claim"], c["reading"]) == (t.claim, reading)]
            for learner in dict.fromkeys(c["learner"] for c in cs):
                mine = [c for c in cs if c["learner"] == learner]
                worse = sum(c["verdict"] == statistics.NOT_REPRODUCED for c in mine)
                worse_holm = sum(c.get("verdict_holm") == statistics.NOT_REPRODUCED
                                 for c in mine)
                out["per_learner"][f"{study} {learner}"] = {
                    "worse": worse, "pairs": len(mine), "worse_holm": worse_holm}
            # identical runs (no evidence) are not worse; too few seeds decide nothing
            verdicts += [c["verdict"] for c in cs if c["verdict"] != statistics.NO_EVIDENCE]
        counts = out["per_learner"].values()
        out = _met(out, verdicts if out["per_learner"] else [NOT_RUN], all(
            v["worse"] == 0 for v in counts))
        out["met_holm"] = (out["evidence"] is None and bool(out["per_learner"])
                           and all(v["worse_holm"] == 0 for v in counts))
        return out
    rows = _rows(comparisons, t)
    checks = []
    for c in rows:
        where = {k: c[k] for k in ("part", "learner", "variant")}
        if t.kind == "not_worse":  # the interval of (predicate - other) does not lie below 0
            than = t.get("than", BASELINE)
            r = (c[t.metric] if than == BASELINE
                 else _against(summary, c, than, t.metric, min_seeds))
            checks.append({**where, **r, "ok": r["ci_high"] >= 0,
                           "rests_on": _lacking([r["verdict"]])})
        elif t.kind == "keeps":  # share of another predicate's gain over the baseline kept
            if c["variant"] != t.get("variant", c["variant"]):
                continue
            theirs = [o for o in comparisons if (o["part"], o["learner"], o["variant"],
                      o["predicate"]) == (c["part"], c["learner"], c["variant"], t.of)]
            gain, base = c[t.metric]["difference"], theirs[0][t.metric]["difference"]
            kept = gain / base if base > 0 else float("nan")
            checks.append({**where, "gain": gain, "gain_of": base, "kept": kept,
                           "ok": bool(base > 0 and kept >= t.share),
                           "rests_on": _lacking([c[t.metric]["verdict"],
                                                 theirs[0][t.metric]["verdict"]])})
        elif t.kind == "at_least":  # the mean over seeds of a per-run share
            acc = c.get("accuracy")
            checks.append({**where, **(acc or {}), "ok": bool(acc and acc["mean"] >= t.value),
                           "rests_on": (statistics.TOO_FEW_SEEDS if acc and acc["n_seeds"]
                                        < min_seeds else None)})
    out["checks"] = checks
    out = _met(out, [x["rests_on"] for x in checks], bool(checks) and
               all(x["ok"] for x in checks))
    # Holm-Bonferroni over the target's cells, where each is a test (not_worse): a cell fails
    # after the correction only when it is worse at Holm's adjusted 5%; keeps and at_least
    # compare estimates with a stated share, with no test to correct.
    out["met_holm"] = None
    if t.kind == "not_worse":
        statistics.holm_verdicts(checks)
        for x in checks:
            x["ok_holm"] = x["verdict_holm"] != statistics.NOT_REPRODUCED
        out["met_holm"] = (out["evidence"] is None and bool(checks)
                           and all(x["ok_holm"] for x in checks))
    return out


def _lacking(verdicts):
    """The first of ``verdicts`` that says the evidence is missing, else None."""
    return next((v for v in verdicts if v in statistics.EVIDENCELESS), None)


def _met(out, verdicts, met: bool) -> dict:
    """A target's record with its outcome: met or not, unless one of the verdicts it rests on
    lacks the evidence (too few seeds, no evidence): then that, and not met."""
    out["evidence"] = _lacking(verdicts)
    out["met"] = met and out["evidence"] is None
    return out


# -------------------------------------------------------------------------------- output
def draw_part(comparisons, part, part_spec, predicates, path_stem) -> None:
    """Rows: each metric's paired difference with no transfer (and the used predictions'
    accuracy); columns: learners; x: the part's axis; a line and 95% band per predicate."""
    colours = {"novel": METHOD_STYLE["prediction"][1], "confident": "tab:green",
               **PREDICATE_COLOURS}
    cs = [c for c in comparisons if c["part"] == part]
    learners = list(dict.fromkeys(c["learner"] for c in cs))
    rows = list(METRICS) + ["accuracy"]
    fig, axes = plt.subplots(len(rows), len(learners), squeeze=False,
                             figsize=(4.2 * len(learners), 2.3 * len(rows) + 0.6))
    single = len({c["x"] for c in cs}) == 1
    for j, learner in enumerate(learners):
        for i, metric in enumerate(rows):
            ax = axes[i, j]
            for k, predicate in enumerate(predicates):
                mine = sorted((c for c in cs if (c["learner"], c["predicate"]) ==
                               (learner, predicate) and metric in c), key=lambda c: c["x"])
                if not mine:
                    continue
                r = [c[metric] for c in mine]
                y = np.array([v.get("difference", v.get("mean")) for v in r])
                lo, hi = np.array([v["ci_low"] for v in r]), np.array([v["ci_high"] for v in r])
                colour = colours.get(predicate, f"C{k}")
                if single:
                    ax.errorbar([k], y, yerr=[y - lo, hi - y], fmt="o", color=colour,
                                label=predicate)
                else:
                    x = np.array([c["x"] for c in mine])
                    ax.plot(x, y, "o-", ms=3, color=colour, label=predicate)
                    ax.fill_between(x, lo, hi, color=colour, alpha=0.2, lw=0)
            if metric != "accuracy":
                ax.axhline(0, color="black", lw=0.7)
                ax.set_yscale("symlog", linthresh=10)
            ax.set_ylabel(METRIC_TEXT.get(metric, "used predictions right")
                          + ("" if metric == "accuracy" else "\nvs no transfer"), fontsize=7)
            if single:
                ax.set_xticks([])
            elif i == len(rows) - 1:
                ax.set_xlabel(f"{part_spec.get('axis', 'variant')} (%)", fontsize=8)
            if i == 0:
                ax.set_title(f"{part}: {SHORT.get(learner, learner)}", fontsize=9)
                ax.legend(fontsize=7)
    fig.suptitle(f"{part}: mean paired difference with no transfer\nand its 95% interval "
                 "(above 0: better than no transfer)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path_stem)


def _ci(r, f=",.0f") -> str:
    v = r.get("difference", r.get("mean"))
    return f"{v:{f}} [{r['ci_low']:{f}}, {r['ci_high']:{f}}]"


def _check_line(x) -> str:
    where = f"{x['part']} {SHORT.get(x['learner'], x['learner'])} {x['variant']}"
    if "kept" in x:
        return f"{where}: kept {x['kept']:.0%} ({x['gain']:,.0f} of {x['gain_of']:,.0f})"
    if "difference" in x:
        return f"{where}: {_ci(x)}"
    return f"{where}: {_ci(x, '.3f')}" if "mean" in x else f"{where}: no used predictions"


def _met_text(t) -> str:
    return t.get("evidence") or ("met" if t["met"] else "not met")


def verdict_sentences(targets) -> list:
    """The study's answer in two or three sentences, from its target checks: how many are
    met, which targets no reading meets and which every reading does, and the reading that
    meets most."""
    names = list(dict.fromkeys(t["target"] for t in targets))
    by_target = {n: [t for t in targets if t["target"] == n] for n in names}
    readings_ = list(dict.fromkeys(t["reading"] for t in targets))
    met = {r: sum(t["met"] for t in targets if t["reading"] == r) for r in readings_}
    none = [n for n, ts in by_target.items() if not any(t["met"] for t in ts)]
    every = [n for n, ts in by_target.items() if all(t["met"] for t in ts)]
    best = max(readings_, key=lambda r: met[r]) if readings_ else None
    out = [f"{sum(t['met'] for t in targets)} of {len(targets)} target checks (target x "
           f"reading) are met."]
    out.append((f"No reading meets {', '.join(none)}" if none else
                "Every target is met by some reading") + "; " +
               (f"every reading meets {', '.join(every)}." if every else
                "none is met by every reading."))
    if best is not None:
        checked = sum(t["reading"] == best for t in targets)
        out.append(f"The reading that meets most is {best}, {met[best]} of the {checked} "
                   "targets it is checked on.")
    return out


def targets_table(targets) -> list:
    """Markdown: a row per target, a column per reading, met or not (or what it lacks)."""
    names = list(dict.fromkeys(t["target"] for t in targets))
    readings_ = list(dict.fromkeys(t["reading"] for t in targets))
    cell = {(t["target"], t["reading"]): _met_text(t) for t in targets}
    text = {t["target"]: t["text"] for t in targets}
    return markdown_table(["target", "what", *readings_],
                          [[n, text[n], *(cell.get((n, r), "–") for r in readings_)]
                           for n in names])


def markdown(name, spec, summary, record, out_dir, base) -> str:
    n_seeds = int(summary.seed.nunique())
    lines = [f"# Study `{name}`", "", f"**Question.** {spec.question}", "",
             f"**Verdict.** {' '.join(verdict_sentences(record['targets']))}", "",
             *targets_table(record["targets"]), "",
             f"Written by `python -m predtransfer experiment={name}` (`make experiments`), from "
             f"experiments/{name}.yaml; {n_seeds} seeds per condition. Each difference is the "
             "mean paired difference with no transfer (or the named reading) over seeds, with "
             "its 95% bootstrap interval (CLAIMS.md's rule), signed so that above 0 is better "
             "for the reading's transfer. Targets were set in the issue before any run; each "
             "is checked for every reading but the one it is measured against.", "",
             "## Targets", ""]
    rows = []
    for t in record["targets"]:
        if t.get("evidence") == NOT_RUN:
            numbers = "the pairs study has no runs under this reading"
        elif t["kind"] == "pairs_share":
            numbers = "; ".join(f"{SHORT[k]} {v['reproduced']} of {v['pairs']}"
                                for k, v in t["per_learner"].items())
        elif t["kind"] == "pairs_not_worse":
            numbers = "; ".join(
                f"{k.split()[0]} {SHORT[k.split()[1]]} {v['worse']} of {v['pairs']} worse"
                for k, v in t["per_learner"].items())
        else:
            bad = [x for x in t["checks"] if not x["ok"]]
            shown = bad or t["checks"][:1]
            numbers = (f"{len(bad)} of {len(t['checks'])} checks fail: " if bad else
                       f"all {len(t['checks'])} checks pass, e.g. ") + "; ".join(
                _check_line(x) for x in shown[:6]) + (" ..." if len(shown) > 6 else "")
        holm = t.get("met_holm")
        rows.append([t["target"], t["reading"], t["text"],
                     t.get("evidence") or ("yes" if t["met"] else "**no**"),
                     "–" if holm is None else "yes" if holm else "**no**", numbers])
    lines += markdown_table(["target", "reading", "what", "met", "met after Holm",
                             "the deciding numbers"], rows)
    lines += ["", "After Holm: the target's cells corrected as one family (Holm-Bonferroni "
              "over their sign-flip p-values): a not-worse target fails only where a cell is "
              "worse at the adjusted 5%, a share of pairs counts the pairs reproduced after "
              "their study's correction; a kept share or an accuracy is an estimate against a "
              "stated value, with no test to correct (–)."
              + (f" With {n_seeds} seeds the smallest sign-flip p-value is 2/2^{n_seeds} = "
                 f"{2 / 2 ** n_seeds:.4f}." if 2 ** n_seeds <= statistics.N_PERMUTATIONS else ""),
              "", "In the parts' tables, contradictions per run (kwik known-ness alone): the "
              "recorded outcomes that were not their pair's most frequent one, over the agent's "
              "training and test, the mean over seeds."]
    for part, p in spec.parts.items():
        cs = [c for c in record["comparisons"] if c["part"] == part]
        lines += ["", f"## {part}", "", f"Figure {p.figure}, {p.get('axis', '')}; overrides "
                  f"{' '.join(p.get('overrides', [])) or '(none)'}.", "",
                  f"![{part}]({(Path(out_dir) / f'{part}.png').relative_to(base)})", ""]
        lines += markdown_table(
            ["learner", "variant", "reading", *(METRIC_TEXT[m] for m in METRICS),
             "used predictions right", "predictions per step", "contradictions per run"],
            [[SHORT[c["learner"]], c["variant"], c["predicate"], *(_ci(c[m]) for m in METRICS),
              _ci(c["accuracy"], ".3f") if "accuracy" in c else "–",
              f"{c['predictions_per_step']:.2f}",
              f"{c['contradictions']:,.0f}" if "contradictions" in c else "–"]
             for c in sorted(cs, key=lambda c: (c["learner"], c["x"], c["predicate"]))])
    for study in spec.get("pairs_studies") or []:
        lines += ["", f"## {study}", "", f"The pairs study `{study}` "
                  f"([{study.upper()}.md](../{study}/{study.upper()}.md)), run first; its "
                  "per-pair verdicts under each reading are there."]
    lines.append("")
    return "\n".join(lines)
