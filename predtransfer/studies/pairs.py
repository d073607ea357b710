"""Studies over many train/test pairs (``kind: pairs`` in experiments/NAME.yaml).

A pairs study runs one figure config (``figure``: its methods and learners) on each pair of
training and test environments, under each reading, and checks its claims pair by pair:
- ``pairs``: name -> the overrides that make the pair (env.train_id=..., env.test_map=...),
  and/or ``generate``: MapSpec fields plus ``pairs`` (how many) and ``seed`` (the first seed):
  grid map pairs drawn by maps/generate.py, written to <study>/maps/, after the named ones;
- ``readings``: name -> overrides (e.g. the predictor), ``{default: []}`` if absent;
- ``claims``: name -> {better: method, than: method, metric: column, text: sentence}: "better
  has a higher ``metric`` than ``than``" (cost of learning: less negative is lower cost),
  paired by seed, 95% bootstrap interval of the mean difference (statistics.paired); optional
  ``lower: true``: better has the lower ``metric`` (a policy gap, a time to the optimum),
  ``skip_readings``: readings where the metric means nothing (stated in the study file), and
  ``share_over``: a method that makes ``than`` better's control, as no transfer makes
  prediction from scratch prediction's: each pair's share of better's gain over it that
  better keeps over ``than`` (statistics.transfer_share), pooled by ``transfer_shares``;
- ``curves``: draw each pair's cumulative-reward figure (for few pairs).

Every pair's runs share one folder, <study>/runs/<pair>/, across readings: a run a reading does
not change has one id and is run once. Outputs: <study>/summary.parquet (every run, with its
pair and reading), comparisons.json, differences.png/.pdf (each pair's paired difference and
interval, per learner and reading), and the report (the study's name in capitals, .md), all in
the study's folder.

From the command line, overrides of a pair's keys (those the study's pairs set, e.g.
env.train_id ... env.test_seed) make one pair of the user's: it is run alone, into a folder of
its own named by the overrides' values (DIR/pair_<values>/summary.parquet, comparisons.json,
differences.png: ``user_pair_folder``).

Where a claim fails, ``diagnose`` says what the predictor got wrong in that pair's test task:
the trained agent's predictions for every (s, a) of the test task, at the first visit
(where the knowledge transfer predicate would use them), against the true consequence.
"""
import json
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402
from scipy import stats  # noqa: E402

from .. import envs  # noqa: E402
from ..analysis import figures, statistics  # noqa: E402
from ..analysis.claims import EFFECT_SIZES  # noqa: E402
from ..analysis.labels import best_variants  # noqa: E402
from ..analysis.statistics import bootstrap_mean_ci  # noqa: E402
from ..analysis.tables import markdown_table  # noqa: E402
from ..core import algorithm as alg  # noqa: E402
from ..core import outcomes  # noqa: E402
from ..core.seeding import phase_seeds  # noqa: E402
from ..envs.grid.generate import MapSpec, write_pair  # noqa: E402
from ..errors import InputError  # noqa: E402
from ..learners import LEARNERS  # noqa: E402
from ..run import runner, store  # noqa: E402
from ..run.conditions import FIGURE_METHODS, conditions  # noqa: E402
from ..run.config import composing  # noqa: E402
from .common import (SHORT, compose_checked, lengths, load_record, need_keys,  # noqa: E402
                     plain, report_path, save_figure, spec_file, with_lengths,
                     write_index_entry, write_record)

RARE = 5  # a pair training met at most this often: a gamma = 0 learner at rate 0.1 is still
          # under 0.41 of the way to its target (1 - 0.9 ** 5), which rounds to no move
FOLLOWED = ["cost_of_learning", "final_cumulative_reward", "convergence_step",
            "final_policy_gap", "epsilon_optimal_step", "lava_deaths",
            "lava_deaths_before_success", "episodes_to_first_success", "final_policy_lava_steps",
            "optimal_lava_steps", "prediction_accuracy"]


# ---------------------------------------------------------------------------- the spec
def study_pairs(spec, out_dir) -> dict:
    """{pair: overrides}: the spec's own, then the generated maps (written to out_dir/maps)."""
    out = {k: list(v) for k, v in (spec.get("pairs") or {}).items()}
    dose = spec.get("dose")
    if dose is not None:  # a pair per line and dose: the line's overrides, the dose's value
        for line, overrides in dose.lines.items():
            for value in dose["values"]:
                out[dose_pair(line, value)] = [*overrides, f"{dose.key}={value}"]
    if spec.get("generate") is not None:
        g = OmegaConf.to_container(spec.generate)
        n, first = int(g.pop("pairs")), int(g.pop("seed"))
        try:
            map_spec = MapSpec(**g)
        except TypeError as e:
            raise InputError(f"{spec_file(spec.name)}: generate", str(e)) from None
        for seed in range(first, first + n):
            train, test = write_pair(seed, map_spec, Path(out_dir) / "maps" / f"seed{seed}")
            out[f"seed{seed}"] = [f"env.train_map={train}", f"env.test_map={test}"]
    return out


def dose_pair(line, value) -> str:
    """The pair of a dose-response study's line at one dose: its name and folder."""
    return f"{line}_{value}"


def _pair_keys(pairs) -> set:
    """The keys the study's pairs set: overriding one of them makes a pair of the user's."""
    return {str(o).split("=", 1)[0] for overrides in pairs.values() for o in overrides}


def check_spec(spec) -> None:
    path = spec_file(spec.name)
    need_keys(spec, ("question", "figure", "claims"), path)
    if spec.get("pairs") is None and spec.get("generate") is None and spec.get("dose") is None:
        raise InputError(path, "give 'pairs', 'generate' or 'dose'")
    if spec.get("dose") is not None:
        for k in ("key", "lines", "values"):
            if spec.dose.get(k) is None:
                raise InputError(path, f"dose lacks {k!r} (key: the override each dose sets; "
                                 "lines: name -> overrides; values: the doses)")
    for claim, c in spec.claims.items():
        for k in ("better", "than", "metric", "text"):
            if k not in c:
                raise InputError(path, f"claim {claim} lacks {k!r}")
        if c.metric in statistics.TIME_METRICS and not c.get("lower"):
            raise InputError(path, f"claim {claim}: {c.metric} is a time to an event, better "
                             "sooner: give lower: true")
        if c.get("share_over") is not None and c.share_over not in FIGURE_METHODS:
            raise InputError(path, f"claim {claim}: share_over {c.share_over!r} is not a "
                             f"method ({', '.join(FIGURE_METHODS)})")


# ------------------------------------------------------------------------------- running
# A pairs study without a readings block runs one reading of no overrides, named so.
IMPLICIT_READINGS = {"default": []}


def run(spec, root, extra) -> Path:
    """Run a pairs study (what is not stored yet) and write its record, the diagnosis of every
    pair's prediction runs included; returns its folder. Overrides of a pair's keys on the
    command line make one pair of the user's, run alone into ``root`` itself."""
    check_spec(spec)
    name = spec.name
    readings = dict(spec.get("readings") or IMPLICIT_READINGS)
    out_dir = Path(root) / name
    keys = _pair_keys(spec.get("pairs") or {}) | (
        {"env.train_map", "env.test_map"} if spec.get("generate") is not None else set())
    user = [o for o in extra if o.split("=", 1)[0] in keys]
    if user:  # the user's own pair: run alone, into a folder of its own under the root
        out_dir, pairs = Path(root) / user_pair_folder(user), {"command_line": user}
        extra = [o for o in extra if o not in user]
    else:
        pairs = study_pairs(spec, out_dir)
    cfgs = {}
    with composing() as compose:
        for pair, pair_overrides in pairs.items():
            for reading, changes in readings.items():
                overrides = [f"figure={spec.figure}", *spec.overrides, *pair_overrides,
                             *changes, *extra, f"figure.name={pair}",
                             f"figure.title='Pair {pair}, reading {reading}'",
                             f"run.results_dir={out_dir}"]
                cfgs[pair, reading] = compose_checked(
                    compose, overrides, f"study {name}, pair {pair}, reading {reading}")
    for cfg in cfgs.values():  # the diagnosis reads each test task's tables
        if envs.member(envs.load(cfg.env), "test_env") is None:
            raise InputError(f"env.domain={envs.module_name(cfg.env)}",
                             "a pairs study diagnoses each pair's predictions in the test "
                             "task's tables, and this domain module has no test_env(cond) "
                             "(see predtransfer/envs/__init__.py)")
    diagnoses = []
    with store.locked(out_dir, f"experiment={name}"):
        ids = runner.run_figures(list(cfgs.values()), name)  # every part: one stream
        parts = [{"pair": pair, "reading": reading, "run_ids": run_ids, "run": lengths(cfg)}
                 for ((pair, reading), cfg), run_ids in zip(cfgs.items(), ids)]
        if spec.get("curves") and not user:  # each pair's curves, under the first reading
            first = next(iter(readings))
            for part in parts:
                if part["reading"] == first:
                    store.write_manifest(store.runs_dir(out_dir, part["pair"]),
                                         part["run_ids"], OmegaConf.to_container(
                                             cfgs[part["pair"], first], resolve=True))
        known = _stored_diagnoses(out_dir, parts)
        for (pair, reading), cfg in cfgs.items():  # what each pair's predictor gets wrong
            for learner in cfg.figure.learners:
                if "prediction" in cfg.figure.methods:
                    found = known.get((pair, reading, learner)) or diagnose(cfg, learner)
                    diagnoses.append({"pair": pair, "reading": reading, "learner": learner,
                                      **found})
        write_record(out_dir, {"name": name, "kind": "pairs", "spec": plain(spec),
                               "root": str(root), "user": bool(user), "pairs": list(pairs),
                               "min_seeds": int(next(iter(cfgs.values())).run.min_seeds),
                               "readings": list(readings), "parts": parts,
                               "diagnoses": diagnoses})
    return out_dir


def user_pair_folder(overrides) -> str:
    """The folder (under run.results_dir) of a pair given on the command line, named by its
    overrides' values (ids and seeds), so that a second pair into the same root gets its own
    folder and never replaces the first one's summary and comparisons."""
    values = [str(o).split("=", 1)[1] for o in overrides]
    return "pair_" + "_".join(re.sub(r"[^A-Za-z0-9.@-]+", "-", v) for v in values)


def _stored_diagnoses(out_dir, parts) -> dict:
    """The diagnoses of the study's record already stored, for the (pair, reading) whose runs
    are the very ones stored (the same run ids: the same trained agents and test tasks, so the
    same diagnosis), keyed by (pair, reading, learner)."""
    try:
        record = load_record(out_dir)
    except InputError:
        return {}
    ran = [(p["pair"], p["reading"], p["run_ids"]) for p in parts]
    same = {(p["pair"], p["reading"]) for p in record.get("parts", [])
            if (p["pair"], p["reading"], p["run_ids"]) in ran}
    return {(d["pair"], d["reading"], d["learner"]): {k: v for k, v in d.items()
                                                       if k not in ("pair", "reading", "learner")}
            for d in record.get("diagnoses", []) if (d["pair"], d["reading"]) in same}


def summary_of(record, out_dir) -> pd.DataFrame:
    """Every run's summary row of a stored pairs study, with its pair and reading."""
    rows = []
    for part in record["parts"]:
        rows += [{**row, "pair": part["pair"], "reading": part["reading"]}
                 for row in with_lengths(store.summary_records(
                     store.runs_dir(out_dir, part["pair"]), part["run_ids"]), part)]
    return pd.DataFrame(rows)


def judge(record, out_dir) -> dict:
    """The claims pair by pair, and the diagnoses a report shows: of every pair where a claim
    is not reproduced, and of a few where all are (for contrast)."""
    spec = OmegaConf.create(record["spec"])
    summary = summary_of(record, out_dir)
    comparisons = compare(summary, spec.claims, record.get("min_seeds", statistics.MIN_SEEDS))
    for group in _groups(comparisons):  # a claim's family: its pairs, one reading and learner
        statistics.holm_verdicts([c for c in comparisons if _group(c) == group])
    stored = {(d["pair"], d["reading"], d["learner"]): d for d in record["diagnoses"]}
    shown = {}
    for c in comparisons:  # what the predictor gets wrong where a claim fails
        key = (c["pair"], c["reading"], c["learner"])
        if c["verdict"] != statistics.REPRODUCED and key not in shown:
            shown[key] = stored[key]
    passing = {(c["pair"], c["reading"], c["learner"]) for c in comparisons} - set(shown)
    for key in sorted(passing)[:: max(1, len(passing) // 6)]:  # a few, for contrast
        shown[key] = stored[key]
    return {"summary": summary, "comparisons": comparisons, "diagnoses": list(shown.values()),
            "not_run": not_run_claims(summary, spec.claims)}


def report(record, out_dir) -> dict:
    """The pairs' comparisons (comparisons.json, summary.parquet), their figure, each pair's
    curves, the report and the index entry, from the study's record and stored runs; returns
    the comparisons and diagnoses."""
    spec, name = OmegaConf.create(record["spec"]), record["name"]
    judged = judge(record, out_dir)
    summary = judged.pop("summary")
    store.write_summary_files(summary, out_dir)
    (out_dir / "comparisons.json").write_text(json.dumps(judged, indent=1))
    draw_verdicts(judged["comparisons"], out_dir / "verdicts")
    draw_differences(judged["comparisons"], spec, out_dir / "differences")
    draw_profiles(judged["comparisons"], spec, out_dir / "profiles")
    if spec.get("dose") is not None:
        draw_dose(judged["comparisons"], spec, out_dir / "dose")
    write_tables(summary, judged["comparisons"], out_dir)
    if record["user"]:
        return judged
    if spec.get("curves"):
        for pair in record["pairs"]:
            figures.draw_figure(out_dir, pair)
    path = report_path(out_dir, name)
    path.write_text(markdown(name, spec, summary, judged, out_dir, path.parent))
    dosed = spec.get("dose") is not None
    write_index_entry(out_dir, {"question": spec.question,
                                "setup": setup_line(spec, record["pairs"], record["readings"]),
                                "figure": "dose.png" if dosed else "verdicts.png",
                                "verdict": " ".join(answer(judged, spec))})
    print(f"[{name}] -> {path}, {out_dir / 'differences.png'}")
    return judged


# ------------------------------------------------------------------------------ verdicts
def compare(summary: pd.DataFrame, spec_claims, min_seeds: int = statistics.MIN_SEEDS) -> list:
    out = []
    for (pair, reading, learner), s in summary.groupby(["pair", "reading", "learner"],
                                                      sort=False):
        for claim, c in spec_claims.items():  # a claim not run: not_run_claims says so
            if not {c.better, c.than} <= set(s.method) or reading in c.get("skip_readings", []):
                continue
            better = {"method": c.better, "variant": s[s.method == c.better].variant.iloc[0]}
            than = {"method": c.than, "variant": s[s.method == c.than].variant.iloc[0]}
            if c.metric in statistics.TIME_METRICS:  # censored: the log-rank test
                out.append({"claim": claim, "pair": pair, "reading": reading,
                            "learner": learner, "env": s.env.iloc[0],
                            **_time_comparison(s, better, than, c.metric, min_seeds)})
                continue
            if c.get("lower"):  # the claim's direction made positive (see _oriented)
                s = _oriented(s, c.metric)
            r = statistics.paired(s, better, than, c.metric, min_seeds=min_seeds)
            _, xs, ys = statistics.paired_values(s, better, than, c.metric)
            if c.get("share_over") in set(s.method):  # than is better's control: the share
                over = {"method": c.share_over,
                        "variant": s[s.method == c.share_over].variant.iloc[0]}
                r["transfer_share"] = statistics.transfer_share(s, better, than, over, c.metric)
            if c.get("lower"):  # the means in the metric's own sign
                r.update(mean_a=-r["mean_a"], mean_b=-r["mean_b"])
            out.append({"claim": claim, "pair": pair, "reading": reading, "learner": learner,
                        "env": s.env.iloc[0], **r,
                        "values": np.column_stack([xs, ys]).tolist()})  # seed by seed
    return out


def not_run_claims(summary: pd.DataFrame, spec_claims) -> list:
    """Each claim, reading and learner whose conditions some pairs did not run (a claim's
    method left out of figure.methods, say): {claim, reading, learner, methods, pairs}, so the
    report says *not run* where ``compare`` has no verdict to give."""
    out = {}
    for (pair, reading, learner), s in summary.groupby(["pair", "reading", "learner"],
                                                      sort=False):
        for claim, c in spec_claims.items():
            missing = [m for m in (c.better, c.than) if m not in set(s.method)]
            if missing and reading not in c.get("skip_readings", []):
                r = out.setdefault((claim, reading, learner), {
                    "claim": claim, "reading": reading, "learner": learner,
                    "verdict": statistics.NOT_RUN, "methods": missing, "pairs": 0})
                r["pairs"] += 1
    return list(out.values())


def _time_comparison(s, better, than, metric, min_seeds) -> dict:
    """A claim on a time to an event (statistics.TIME_METRICS: sooner is better), a run
    without the event censored at its end: statistics.time_to_event with the other method's
    events later as the claim's direction, given with the claim's method as ``a``."""
    r = statistics.time_to_event(s, than, better, metric, min_seeds=min_seeds)
    _, ys, xs = statistics.paired_values(s, than, better, metric)
    r.update(a=r["b"], b=r["a"], mean_a=r["mean_b"], mean_b=r["mean_a"], km_a=r["km_b"],
             km_b=r["km_a"])
    # seed by seed in the claim's direction (sooner above), as _oriented gives the others
    return {**r, "values": np.column_stack([-xs, -ys]).tolist()}


def _oriented(summary, metric) -> pd.DataFrame:
    """The summary with ``metric`` negated, for a claim whose better method has the lower
    value: the paired difference, the seed-by-seed values (the normalised improvement over
    |the control's mean|, the probability of improvement) then read in the claim's
    direction, positive when better is lower, as for every other claim."""
    return summary.assign(**{metric: -summary[metric].astype(float)})


def counted(comparisons, claim, reading, learner) -> dict:
    """Over the pairs of a claim, reading and learner: how many reproduced and not, before and
    after Holm (what the index line and the per-pair figure's legend say)."""
    cs = [c for c in comparisons if _group(c) == (claim, reading, learner)]
    out = {"pairs": len(cs),
           "reproduced": sum(c["verdict"] == statistics.REPRODUCED for c in cs),
           "not_reproduced": sum(c["verdict"] == statistics.NOT_REPRODUCED for c in cs),
           "reproduced_holm": sum(c["verdict_holm"] == statistics.REPRODUCED for c in cs),
           "not_reproduced_holm": sum(c["verdict_holm"] == statistics.NOT_REPRODUCED
                                      for c in cs)}
    if cs and all("transfer_share" in c for c in cs):  # a share claim: its effect size counts
        judged = [_share_verdict(c) for c in cs]
        out.update(transfer=judged.count(statistics.TRANSFER),
                   negligible=judged.count(statistics.NEGLIGIBLE_TRANSFER))
    return out


def _scores(cs) -> list:
    """Each pair's per-seed normalised improvement (statistics.normalised_improvement), the
    pairs whose control has mean 0 left out."""
    values = (np.asarray(c["values"], float) for c in cs)
    return [x for x in (statistics.normalised_improvement(v[:, 0], v[:, 1]) for v in values)
            if x is not None]


def pooled(comparisons, claim, reading, learner) -> dict:
    """Over pairs (each pair a task, its seeds the runs; the question is about worlds):
    - the interquartile mean of the per-seed normalised improvement of better over than
      (``_scores``: the difference over |than's mean| in the same pair, so that pairs of very
      different costs weigh alike) with its stratified bootstrap interval, and the pairs left
      out for a than of mean 0;
    - the probability of improvement P(better > than) with its interval;
    - the share of pairs reproduced, before and after Holm (``counted``);
    - the mean of the per-pair mean differences with its bootstrap interval over pairs (in
      the metric's own units: dominated by the pairs of largest cost)."""
    cs = [c for c in comparisons if _group(c) == (claim, reading, learner)]
    if not cs:
        return {}
    counts = counted(comparisons, claim, reading, learner)
    mean, lo, hi = bootstrap_mean_ci(np.array([c["difference"] for c in cs]),
                                     statistics.N_BOOT, statistics.SEED)
    scores = _scores(cs)
    iqm = statistics.iqm_ci(scores) if scores else (np.nan,) * 3
    pi = statistics.probability_of_improvement([np.asarray(c["values"], float) for c in cs])
    return {**counts, "share": counts["reproduced"] / len(cs), "mean": float(mean),
            "ci_low": float(lo), "ci_high": float(hi), "iqm": iqm[0], "iqm_low": iqm[1],
            "iqm_high": iqm[2], "unscaled_pairs": len(cs) - len(scores),
            "p_improvement": pi[0], "p_improvement_low": pi[1], "p_improvement_high": pi[2]}


PROFILE_TAUS = np.linspace(-1, 1, 81)  # normalised improvement: -1 twice than's cost, 1 none


def draw_profiles(comparisons, spec, path_stem) -> None:
    """The performance profile of each claim and learner, a curve per reading: the share of
    all (pair, seed) runs whose normalised improvement exceeds tau, with its 95% stratified
    bootstrap band (statistics.performance_profile)."""
    groups = _groups(comparisons)
    claims_ = list(dict.fromkeys(g[0] for g in groups))
    learners = list(dict.fromkeys(g[2] for g in groups))
    readings = list(dict.fromkeys(g[1] for g in groups))
    fig, axes = plt.subplots(len(claims_), len(learners), squeeze=False,
                             figsize=(3.4 * len(learners), 2.6 * len(claims_) + 0.6))
    colours = plt.cm.tab10.colors
    for i, claim in enumerate(claims_):
        for j, learner in enumerate(learners):
            ax = axes[i, j]
            for k, reading in enumerate(readings):
                scores = _scores([c for c in comparisons
                                  if _group(c) == (claim, reading, learner)])
                if not scores:
                    continue
                share, lo, hi = statistics.performance_profile(scores, PROFILE_TAUS)
                ax.plot(PROFILE_TAUS, share, color=colours[k % 10], lw=1.2, label=reading)
                ax.fill_between(PROFILE_TAUS, lo, hi, color=colours[k % 10], alpha=0.2, lw=0)
            ax.axvline(0, color="black", lw=0.7)
            c0 = spec.claims[claim]
            ax.set_title(f"{claim}, {SHORT[learner]}: {c0.better} vs {c0.than}", fontsize=8)
            ax.set_xlabel(f"normalised improvement tau ({c0.metric})", fontsize=7)
            ax.set_ylabel("share of runs > tau", fontsize=7)
            ax.set_ylim(0, 1)
            if ax.get_legend_handles_labels()[0]:  # none where every pair's control has mean 0
                ax.legend(fontsize=6)
    fig.suptitle("Performance profiles over pairs x seeds (right of 0: better than the "
                 "control; bands: 95% stratified bootstrap)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path_stem)


# ------------------------------------------------------------------------ dose-response
def _dose_cells(comparisons, spec) -> dict:
    """{(learner, line): [each dose's share comparison or None]} of a dose-response study's
    claim with a transfer share (its first), under its first reading."""
    dose = spec.dose
    claim = next(k for k, c in spec.claims.items() if c.get("share_over") is not None)
    first = next(iter(dict.fromkeys(c["reading"] for c in comparisons)))
    by = {(c["learner"], c["pair"]): c for c in comparisons
          if c["claim"] == claim and c["reading"] == first and "transfer_share" in c}
    learners = list(dict.fromkeys(c["learner"] for c in comparisons))
    return {(learner, line): [by.get((learner, dose_pair(line, v))) for v in dose["values"]]
            for learner in learners for line in dose.lines}


def _share_verdict(c) -> str:
    return statistics.transfer_verdict(c["transfer_share"],
                                       EFFECT_SIZES["transfer_share_minimum"])


DOSE_SHOWN = (-1.0, 1.2)  # the dose figure's share axis: a share below -100% reads off it


def draw_dose(comparisons, spec, path_stem) -> None:
    """Transfer's dose-response: per learner, the share of prediction's gain that is transfer
    (with its 95% bootstrap band) against the dose, a line per training task; the stated
    minimum dotted."""
    cells = _dose_cells(comparisons, spec)
    learners = list(dict.fromkeys(k[0] for k in cells))
    values = list(spec.dose["values"])
    fig, axes = plt.subplots(1, len(learners), squeeze=False,
                             figsize=(4.2 * len(learners), 3.4))
    colours = plt.cm.tab10.colors
    for j, learner in enumerate(learners):
        ax = axes[0, j]
        for k, line in enumerate(spec.dose.lines):
            pts = [(i, c["transfer_share"]) for i, c in enumerate(cells[learner, line])
                   if c is not None and c["transfer_share"]["share"] is not None]
            if not pts:
                continue
            x = [i for i, _ in pts]
            ax.plot(x, [t["share"] for _, t in pts], "o-", color=colours[k % 10], lw=1.3,
                    ms=3, label=line)
            ax.fill_between(x, [t["ci_low"] for _, t in pts], [t["ci_high"] for _, t in pts],
                            color=colours[k % 10], alpha=0.18, lw=0)
        ax.axhline(0, color="black", lw=0.7)
        ax.axhline(EFFECT_SIZES["transfer_share_minimum"], color="black", lw=0.7, ls=":")
        ax.set_ylim(*DOSE_SHOWN)
        ax.yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(1.0))
        ax.set_xticks(range(len(values)), [f"{v:,}" for v in values], fontsize=7, rotation=30)
        ax.set_xlabel(spec.dose.get("label", spec.dose.key), fontsize=8)
        ax.set_ylabel("share of prediction's gain that is transfer", fontsize=8)
        ax.set_title(LEARNERS[learner].TITLE, fontsize=9)
        ax.legend(fontsize=7, title="training task", title_fontsize=7)
    fig.suptitle("Transfer's dose-response: (prediction - scratch) / (prediction - no "
                 "transfer), cost of learning\nbands: 95% bootstrap over seeds; dotted: the "
                 f"stated minimum; the axis shows {DOSE_SHOWN[0]:.0%} to {DOSE_SHOWN[1]:.0%}",
                 fontsize=8)
    fig.tight_layout()
    save_figure(fig, path_stem)


def dose_sentences(comparisons, spec) -> list:
    """The dose-response study's answer, per learner, from its shares: at how many (training
    task, dose) cells the share is shown above the minimum (transfer), below it (negligible)
    or neither; and at the largest dose, each training task's share."""
    cells = _dose_cells(comparisons, spec)
    out = []
    for learner in dict.fromkeys(k[0] for k in cells):
        found = [c for (lr, _), cs in cells.items() if lr == learner for c in cs
                 if c is not None]
        counts = pd.Series([_share_verdict(c) for c in found]).value_counts()
        last = [(line, cs[-1]) for (lr, line), cs in cells.items()
                if lr == learner and cs[-1] is not None]
        at_most = ", ".join(f"{line} {_share_text(c['transfer_share'])}" for line, c in last)
        out.append(f"{LEARNERS[learner].TITLE}: transfer shown in "
                   f"{counts.get(statistics.TRANSFER, 0)} of {len(found)} cells, negligible "
                   f"transfer in {counts.get(statistics.NEGLIGIBLE_TRANSFER, 0)}, undecided in "
                   f"{counts.get(statistics.UNDECIDED, 0)}; after {spec.dose['values'][-1]:,} "
                   f"training steps: {at_most}.")
    return out


def _share_text(t) -> str:
    if t["share"] is None:
        return "no gain to share"
    return f"{t['share']:.0%} [{t['ci_low']:.0%}, {t['ci_high']:.0%}]"


def dose_lines(comparisons, spec, out_dir, base) -> list:
    """The report's dose-response section: its answer, figure and table."""
    cells = _dose_cells(comparisons, spec)
    values = list(spec.dose["values"])
    rows = [[SHORT[learner], line, *(("–" if c is None else
                                      f"{_share_text(c['transfer_share'])} {_share_verdict(c)}")
                                     for c in cs)]
            for (learner, line), cs in cells.items()]
    return ["", "## Dose-response", "", *dose_sentences(comparisons, spec), "",
            f"![dose-response]({(Path(out_dir) / 'dose.png').relative_to(base)})", "",
            "The share of prediction's gain over no transfer that is transfer, (prediction - "
            "scratch) / (prediction - no transfer) in the cost of learning, with its 95% "
            "bootstrap interval over seeds and its verdict against the stated minimum "
            "(conf/verdicts.yaml), per learner, training task and dose "
            f"({spec.dose.get('label', spec.dose.key)}):", "",
            *markdown_table(["learner", "training task", *(f"{v:,}" for v in values)], rows)]


def _group(c) -> tuple:
    return c["claim"], c["reading"], c["learner"]


def _groups(comparisons):
    return list(dict.fromkeys(map(_group, comparisons)))


def answer(judged, spec) -> list:
    """The study's verdict in a few sentences: a dose-response study's per learner
    (dose_sentences), another's over its claim cells (verdict_sentences)."""
    if spec.get("dose") is not None:
        return dose_sentences(judged["comparisons"], spec)
    return verdict_sentences(judged["comparisons"], judged.get("not_run", ()))


def _cell_counts(comparisons) -> dict:
    """{(claim, reading, learner): counted} over the pairs, in the comparisons' order."""
    return {g: counted(comparisons, *g) for g in _groups(comparisons)}


def _are(n: int) -> str:
    return f"{n} is" if n == 1 else f"{n} are"


def _named(g) -> str:
    return f"{g[0]} ({g[1]}, {SHORT[g[2]]})"


def verdict_sentences(comparisons, unrun=()) -> list:
    """The study's answer in two or three sentences, from its pair verdicts alone: how many
    claim cells (claim, reading, learner) are reproduced on every pair, on most pairs and
    not reproduced on none, and not reproduced on at least one (the worst named); for the
    claims judged by the share of the gain that is transfer, on how many pair verdicts it is
    shown above and below its minimum; and the cells not run (``unrun``)."""
    counts = _cell_counts(comparisons)
    plain = {g: p for g, p in counts.items() if "transfer" not in p}
    shares = {g: p for g, p in counts.items() if "transfer" in p}
    every = [g for g, p in plain.items() if p["reproduced"] == p["pairs"]]
    most = [g for g, p in plain.items() if p["not_reproduced"] == 0
            and p["pairs"] / 2 < p["reproduced"] < p["pairs"]]
    against = sorted((g for g, p in plain.items() if p["not_reproduced"]),
                     key=lambda g: -plain[g]["not_reproduced"] / plain[g]["pairs"])
    n_pairs = sorted({p["pairs"] for p in counts.values()})
    over = (f"{n_pairs[0]}" if len(n_pairs) == 1 else f"{n_pairs[0]}-{n_pairs[-1]}")
    silent = [g for g in plain if all(c["verdict"] in statistics.EVIDENCELESS
                                      for c in comparisons if _group(c) == g)]
    out = [f"Of {len(plain)} claim cells (claim, reading, learner; each judged pair by pair "
           f"on {over} pairs), {_are(len(every))} reproduced on every pair and {len(most)} "
           "more on most pairs and not reproduced on any"
           + (f"; {len(silent)} have no verdict on any pair (too few seeds or no evidence)"
              if silent else "") + "."]
    if against:
        worst = ", ".join(f"{_named(g)} on {plain[g]['not_reproduced']} of "
                          f"{plain[g]['pairs']}" for g in against[:3])
        out.append(f"{_are(len(against))} not reproduced on at least one pair, most often "
                   f"{worst}.")
    else:
        out.append("None is not reproduced on any pair.")
    if shares:
        transfer = sum(p["transfer"] for p in shares.values())
        negligible = sum(p["negligible"] for p in shares.values())
        total = sum(p["pairs"] for p in shares.values())
        out[-1] = out[-1][:-1] + (
            f"; the share of prediction's gain that is transfer is shown above its minimum "
            f"on {transfer} of {total} pair verdicts and below it on {negligible}.")
    if unrun:
        named = ", ".join(_named((r["claim"], r["reading"], r["learner"])) for r in unrun)
        out[-1] = out[-1][:-1] + f"; not run (no verdict): {named}."
    return out


def _cell_text(p) -> str:
    if "transfer" in p:
        return f"transfer {p['transfer']}, negligible {p['negligible']} of {p['pairs']}"
    return f"{p['reproduced']} / {p['not_reproduced']} of {p['pairs']}"


def verdict_table(comparisons) -> list:
    """Markdown rows (reading, learner) x columns (claim): the pairs where the claim is
    reproduced / not reproduced (a share claim: transfer shown above / below its minimum)."""
    counts = _cell_counts(comparisons)
    claims_ = list(dict.fromkeys(g[0] for g in counts))
    rows = list(dict.fromkeys((g[1], g[2]) for g in counts))
    return markdown_table(["reading", "learner", *claims_],
                          [[r, SHORT[lr], *(_cell_text(counts[c, r, lr])
                                            if (c, r, lr) in counts else "–" for c in claims_)]
                           for r, lr in rows])


def draw_verdicts(comparisons, path_stem) -> None:
    """The verdict table as a heatmap: per (reading, learner) and claim, the pairs reproduced
    less those not, over the pairs (a share claim: transfer shown less negligible), green
    for every pair one way, red for every pair the other."""
    counts = _cell_counts(comparisons)
    claims_ = list(dict.fromkeys(g[0] for g in counts))
    rows = list(dict.fromkeys((g[1], g[2]) for g in counts))
    score = np.full((len(rows), len(claims_)), np.nan)
    text = [["" for _ in claims_] for _ in rows]
    for i, (r, lr) in enumerate(rows):
        for j, c in enumerate(claims_):
            p = counts.get((c, r, lr))
            if p is None:
                continue
            yes, no = ((p["transfer"], p["negligible"]) if "transfer" in p
                       else (p["reproduced"], p["not_reproduced"]))
            score[i, j] = (yes - no) / p["pairs"]
            text[i][j] = f"{yes}/{no}"
    fig, ax = plt.subplots(figsize=(1.6 + 0.9 * len(claims_), 1.0 + 0.32 * len(rows)))
    ax.imshow(np.ma.masked_invalid(score), cmap="RdYlGn", vmin=-1, vmax=1, aspect="auto")
    for i in range(len(rows)):
        for j in range(len(claims_)):
            ax.text(j, i, text[i][j], ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(claims_)), claims_, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(len(rows)), [f"{r}, {SHORT[lr]}" for r, lr in rows], fontsize=8)
    n = sorted({p["pairs"] for p in counts.values()})
    ax.set_title("Pairs where each claim is reproduced / not (share claims: transfer above /\n"
                 f"below its minimum), of {'/'.join(map(str, n))} pairs; green: all one way",
                 fontsize=8)
    fig.tight_layout()
    save_figure(fig, path_stem)


def setup_line(spec, pairs, readings) -> str:
    return (f"figure {spec.figure}; {len(pairs)} pairs; readings {', '.join(readings)}; "
            f"overrides {' '.join(spec.overrides)}")


# ----------------------------------------------------------------------------- diagnosis
def diagnose(cfg, learner: str, seed: int = 0) -> dict:
    """What the trained agent's predictor would tell the learner in the test task.

    For every (s, a) of the test task's states reachable from its start, with fresh
    environment-centric knowledge (a first visit, where the predicate is meant to fire): does
    the knowledge transfer predicate fire, and is the prediction's s' the real one, and its
    reward within 0.05 of the real one (the smallest gap between two of the grid's rewards is
    0.09)? In a stochastic task: the chance that the real next state is another one, and
    the reward against the expected one. Also how many of the test task's agent-centric
    states training never met."""
    cond = next(c for c in conditions(cfg) if c["method"] == "prediction"
                and c["learner"] == learner)
    p = alg.Params(**cond["params"])
    train_seed, _ = phase_seeds(cond["root_seed"], seed)
    ak, _ = runner.trained_agent(cond, p, train_seed,
                                 store.training_cache_dir(cfg.run.results_dir))
    env = envs.of(cond).test_env(cond)
    n_states, n_actions = env.next_state.shape
    ek = alg.new_env_knowledge(n_states, n_actions, 0.0, p.learner)
    _, _, prediction_for = alg.step_kernels_for(p)
    reach = outcomes.reachable(env)
    fired = wrong_s = wrong_r = wrong_rare = 0
    unseen = set()
    wrong_pairs = {}
    for s in reach:
        d = int(env.agent_state[s])
        for a in range(n_actions):
            if ak.T_a[env.pair[d, a]] == 0:
                unseen.add(d)
            ok, s_hat, r_hat = prediction_for(env, ek, ak, p, s, d, a, 10 ** 9)
            if not ok:
                continue
            fired += 1
            # in a stochastic task: the chance that the real outcome is another state (a
            # share of a wrong prediction), and the expected reward
            bad_s = 1.0 - outcomes.successors(env, s, a).get(int(s_hat), 0.0)
            bad_r = abs(r_hat - env.reward[s, a]) > 0.05
            wrong_s += bad_s
            wrong_r += bad_r
            if bad_s > 0.5 or bad_r:  # (a stochastic task: more likely wrong than right)
                wrong_pairs[(d, a)] = wrong_pairs.get((d, a), 0) + 1
                wrong_rare += ak.T_a[env.pair[d, a]] <= RARE
    n_d = len({int(env.agent_state[s]) for s in reach})
    worst = sorted(wrong_pairs.items(), key=lambda kv: -kv[1])[:3]
    return {"test_pairs": len(reach) * n_actions, "predicted": fired,
            "wrong_next_state": wrong_s / max(fired, 1), "wrong_reward": wrong_r / max(fired, 1),
            "wrong_from_rare_pairs": wrong_rare / max(sum(wrong_pairs.values()), 1),
            "agent_states_in_test": n_d, "agent_states_unseen_in_training": len(unseen),
            "worst_pairs": [{"d": int(d), "a": int(a), "cells": int(n), "T_a":
                             int(ak.T_a[env.pair[d, a]])} for (d, a), n in worst]}


def explain(d: dict, typical: dict) -> str:
    """One sentence on a failing pair's diagnosis, against the passing pairs' medians."""
    if not d:
        return ""
    wrong = d["wrong_next_state"] + d["wrong_reward"]
    unseen = (f"{d['agent_states_unseen_in_training']} of the test task's "
              f"{d['agent_states_in_test']} agent-centric states never met in training")
    if wrong < 0.01:
        return ("the predictions the predicate would use are right (under 1% wrong): the "
                "cause is not a wrong prediction, and this diagnosis does not find it; "
                f"{unseen} (no prediction there)")
    parts = [f"{100 * d['wrong_next_state']:.0f}% of the predictions the predicate would use "
             f"name the wrong next state (passing pairs: {100 * typical['wrong_next_state']:.0f}%)",
             f"{100 * d['wrong_reward']:.0f}% the wrong reward "
             f"({100 * typical['wrong_reward']:.0f}%)",
             f"{100 * d['wrong_from_rare_pairs']:.0f}% of the wrong ones from agent-centric "
             f"pairs training met at most {RARE} times", unseen]
    if d["worst_pairs"]:
        w = d["worst_pairs"][0]
        parts.append(f"worst: agent-centric state {w['d']}, action {w['a']} (wrong in "
                     f"{w['cells']} states; met {w['T_a']} times in training)")
    return "; ".join(parts)


# ---------------------------------------------------------------------------- the outputs
def draw_differences(comparisons, spec, path_stem) -> None:
    groups = _groups(comparisons)
    claims_ = list(dict.fromkeys(g[0] for g in groups))
    learners = list(dict.fromkeys(g[2] for g in groups))
    readings = list(dict.fromkeys(g[1] for g in groups))
    pairs = list(dict.fromkeys(c["pair"] for c in comparisons))
    fig, axes = plt.subplots(len(claims_), len(learners), squeeze=False,
                             figsize=(3.2 + 0.28 * len(pairs) * len(learners),
                                      2.6 * len(claims_) + 0.6))
    colours = plt.cm.tab10.colors
    for i, claim in enumerate(claims_):
        for j, learner in enumerate(learners):
            ax = axes[i, j]
            extent = 0.0  # the panel's largest |interval end|: a log scale only for large ones
            for k, reading in enumerate(readings):
                cs = {c["pair"]: c for c in comparisons
                      if _group(c) == (claim, reading, learner)}
                if not cs:  # a reading the claim skips
                    continue
                x = np.array([pairs.index(p) for p in cs]) + (k - (len(readings) - 1) / 2) * 0.25
                y = np.array([c["difference"] for c in cs.values()])
                lo = np.array([c["ci_low"] for c in cs.values()])
                hi = np.array([c["ci_high"] for c in cs.values()])
                p = counted(comparisons, claim, reading, learner)
                extent = max(extent, float(np.nanmax(np.abs(np.r_[lo, hi, 0.0]))))
                ax.errorbar(x, y, yerr=[y - lo, hi - y], fmt="o", ms=3, lw=1,
                            color=colours[k % 10],
                            label=f"{reading}: {p['reproduced']}/{p['pairs']} reproduced")
            ax.axhline(0, color="black", lw=0.7)
            if extent >= 100:  # costs and steps span decades; a policy gap is below 1
                ax.set_yscale("symlog", linthresh=10)
            ax.set_xticks(range(len(pairs)), pairs, rotation=60, fontsize=6)
            c0 = spec.claims[claim]
            ax.set_title(f"{claim}, {SHORT[learner]}: {c0.better} - {c0.than}", fontsize=8)
            ax.set_ylabel(f"paired diff., {c0.metric}", fontsize=7)
            ax.legend(fontsize=6)
    fig.suptitle("Per pair: mean paired difference and its 95% interval (above 0: the claim's "
                 "direction)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path_stem)


def _fmt(x, f=",.0f"):
    return "–" if x is None or (isinstance(x, float) and np.isnan(x)) else format(x, f)


def _interval(mean, low, high) -> str:
    """'mean [low, high]' in the metric's own units: whole numbers from 10 on (costs, steps),
    three decimals below (a policy gap in reward per step)."""
    values = [abs(v) for v in (mean, low, high) if v is not None and not np.isnan(v)]
    f = ",.0f" if not values or max(values) >= 10 else ".3f"
    return f"{_fmt(mean, f)} [{_fmt(low, f)}, {_fmt(high, f)}]"


PER_PAIR, MEANS = "per_pair.csv", "means.csv"  # beside comparisons.json, in the study's folder


def _share_of(c) -> tuple:
    """A comparison's transfer share and its interval (None where it has none)."""
    x = c.get("transfer_share") or {}
    return x.get("share"), x.get("ci_low"), x.get("ci_high")


def transfer_shares(comparisons) -> list:
    """Per claim with a transfer share, reading and learner, over its pairs: the median share
    with its 95% percentile bootstrap interval over pairs (scipy.stats.bootstrap; a median,
    since a pair whose gain is small has a share far from the rest), the quartiles, and the
    pairs where prediction gains nothing over no transfer (no share)."""
    out = []
    for claim, reading, learner in _groups(comparisons):
        cs = [c for c in comparisons if _group(c) == (claim, reading, learner)
              and "transfer_share" in c]
        if not cs:
            continue
        shares = np.array([c["transfer_share"]["share"] for c in cs
                           if c["transfer_share"]["share"] is not None])
        row = {"claim": claim, "reading": reading, "learner": learner, "pairs": len(cs),
               "without_gain": len(cs) - len(shares), "median": None, "low": None,
               "high": None, "q1": None, "q3": None}
        if len(shares) > 1:
            ci = stats.bootstrap((shares,), np.median, n_resamples=statistics.POOLED_BOOT,
                                 method=statistics.BOOTSTRAP_METHOD,
                                 rng=np.random.default_rng(statistics.SEED)).confidence_interval
            row.update(median=float(np.median(shares)), low=float(ci.low), high=float(ci.high),
                       q1=float(np.quantile(shares, 0.25)), q3=float(np.quantile(shares, 0.75)))
        out.append(row)
    return out


LAVA = ["lava_deaths", "episodes", "final_policy_lava_steps", "optimal_lava_steps"]


def optimum_lines(summary) -> list:
    """Where the runs valued their greedy policy against the optimum (envs.yardstick_facts):
    per reading, learner and method (abstract policy at each pair's chosen tau,
    labels.best_variants), over all pairs and seeds, the mean final policy gap, the
    runs ending epsilon-optimal, the median time to an epsilon-optimal policy and, where the
    runs count lava, the lava steps per episode while learning, of the final greedy policy
    and of the optimal one."""
    if "final_policy_gap" not in summary or summary.final_policy_gap.isna().all():
        return []
    lava = all(c in summary and summary[c].notna().any() for c in LAVA)
    summary = pd.concat([best_variants(g) for _, g in  # abstract policy: each pair's tau
                         summary.groupby(["pair", "reading"], sort=False)], ignore_index=True)
    rows = []
    for (reading, learner, method), g in summary.groupby(["reading", "learner", "method"],
                                                         sort=False):
        ends = g.ends_epsilon_optimal.astype(float)
        row = [reading, SHORT[learner], method, f"{g.final_policy_gap.astype(float).mean():.4f}",
               f"{int(ends.sum())} of {len(g)}",
               _fmt(float(np.median(g.epsilon_optimal_step.astype(float))))]
        if lava:
            row += [f"{(g.lava_deaths / g.episodes).mean():.2f}",
                    f"{g.final_policy_lava_steps.astype(float).mean():.2f}",
                    f"{g.optimal_lava_steps.astype(float).mean():.2f}"]
        rows.append(row)
    header = ["reading", "learner", "method", "final policy gap (mean)",
              "runs ending epsilon-optimal", "epsilon-optimal from step (median)"]
    if lava:
        header += ["lava steps per episode, learning", "final greedy policy's",
                   "optimal policy's"]
    steps = int(summary.steps.iloc[0]) if "steps" in summary else None
    return ["", "## Against the optimum", "",
            "Each run's greedy policy against the optimal one (value iteration on the test "
            "task's true tables, the learner's gamma; envs.yardstick_facts), over every pair "
            "and seed: the final gap in reward per step from the start (optimal less greedy), "
            "the runs whose final policy is epsilon-optimal, and the median first checkpoint "
            "from which the policy stays epsilon-optimal (a run that does not end so counts "
            f"as its length + 1{f', {steps + 1:,}' if steps else ''})"
            + ("; and the steps into lava per episode: while learning (all of the test "
               "task's), in one episode of the final greedy policy, and of the optimal "
               "policy." if lava else "."), "", *markdown_table(header, rows)]


def write_tables(summary, comparisons, out_dir) -> None:
    """The per-pair tables a report links to, as CSV: each claim's comparison on each pair,
    and each condition's means of the followed metrics."""
    keep = ["pair", "reading", "learner", "claim", "metric", "n_seeds", "steps", "mean_a", "mean_b",
            "difference", "ci_low", "ci_high", "verdict", "p_value", "p_holm", "verdict_holm"]
    shares = ["transfer_share", "transfer_share_low", "transfer_share_high"]
    pd.DataFrame([{**{k: c.get(k) for k in keep},
                   **dict(zip(shares, _share_of(c)))} for c in comparisons],
                 columns=keep + shares).to_csv(Path(out_dir) / PER_PAIR, index=False)
    cols = [c for c in FOLLOWED if c in summary and summary[c].notna().any()]
    summary.groupby(["pair", "reading", "learner", "method"], sort=False)[cols].mean() \
        .reset_index().to_csv(Path(out_dir) / MEANS, index=False)


def markdown(name, spec, summary, record, out_dir, base) -> str:
    comparisons = record["comparisons"]
    lines = [f"# Study `{name}`", "", f"**Question.** {spec.question}", "",
             f"**Verdict.** {' '.join(answer(record, spec))}", ""]
    if spec.get("dose") is None:
        lines += ["Pairs where each claim is reproduced / not reproduced (a share claim: "
                  "transfer shown above / below its minimum), of the pairs judged:", "",
                  *verdict_table(comparisons), "",
                  f"![verdicts]({(Path(out_dir) / 'verdicts.png').relative_to(base)})", ""]
    lines += [f"Written by `python -m predtransfer experiment={name}` (`make experiments`), "
              f"from experiments/{name}.yaml. Claims, each paired by seed with the 95% "
              "bootstrap interval of the mean difference (CLAIMS.md's rule):", ""]
    lines += [f"- **{k}**: {c.text} ({c.better} vs {c.than}, {c.metric}"
              f"{', lower is better' if c.get('lower') else ''})" for k, c in spec.claims.items()]
    n_seeds = int(summary.seed.nunique())
    lines += ["", f"{n_seeds} seeds per condition. Pooled over pairs (each pair a task, its "
              "seeds the runs), as rliable computes it (statistics.py): the **interquartile "
              "mean** of the normalised improvement (per seed, the claim's better method's "
              "value minus the control's, over |the control's mean| in the same pair: for the "
              "cost of learning 1 is no cost left, 0 the control's cost, -1 twice it) and the "
              "**probability of improvement** P(better > control) (per pair over its runs, "
              "averaged over pairs), each with its 95% stratified bootstrap interval (seeds "
              "resampled within each pair); the performance profile below shows the whole "
              "distribution. Beside them: the share of pairs where the claim is reproduced, "
              "the same after the Holm-Bonferroni correction over the pairs of the claim, "
              "reading and learner (sign-flip p-values: a pair's verdict whose adjusted "
              "p-value is not below 5% becomes inconclusive"
              + (f"; with {n_seeds} seeds the test is exact and its smallest p-value is "
                 f"2/2^{n_seeds} = {2 / 2 ** n_seeds:.4f}, against Holm's first threshold of "
                 "5% / the number of pairs" if 2 ** n_seeds <= statistics.N_PERMUTATIONS else "")
              + "); for a claim with a transfer share, the pairs whose share's interval lies "
              "above the stated minimum (transfer) and below it (negligible: "
              "conf/verdicts.yaml), the effect size its verdict needs; and the mean over "
              "pairs of the per-pair mean difference in the metric's "
              "units, with its 95% bootstrap interval over pairs (dominated by the costliest "
              "pairs).", "", "## Pooled", ""]
    rows = []
    for claim, reading, learner in _groups(comparisons):
        p = pooled(comparisons, claim, reading, learner)
        unscaled = (f" ({p['unscaled_pairs']} pairs unscaled: control's mean 0)"
                    if p["unscaled_pairs"] else "")
        rows.append([claim, reading, SHORT[learner],
                     f"{_fmt(p['iqm'], '.2f')} [{_fmt(p['iqm_low'], '.2f')}, "
                     f"{_fmt(p['iqm_high'], '.2f')}]{unscaled}",
                     f"{p['p_improvement']:.2f} [{p['p_improvement_low']:.2f}, "
                     f"{p['p_improvement_high']:.2f}]",
                     f"{p['reproduced']} of {p['pairs']}", p["not_reproduced"],
                     f"{p['reproduced_holm']} / {p['not_reproduced_holm']}",
                     (f"{p['transfer']} / {p['negligible']}" if "transfer" in p else "–"),
                     _interval(p["mean"], p["ci_low"], p["ci_high"])])
    lines += markdown_table(["claim", "reading", "learner", "IQM of normalised improvement "
                             "[95% CI]", "P(better > control) [95% CI]", "pairs reproduced",
                             "not reproduced", "after Holm: reproduced / not",
                             "share claims: transfer / negligible pairs",
                             "mean difference [95% CI over pairs]"], rows)
    unrun = record.get("not_run", [])
    lines += [""] * bool(unrun) + [
        f"- {r['claim']} ({r['reading']}, {SHORT[r['learner']]}): **not run** on {r['pairs']} "
        f"pairs, no verdict ({', '.join(r['methods'])} not run)" for r in unrun]
    shares = transfer_shares(comparisons)
    if shares:
        lines += ["", "The share of prediction's gain over no transfer that is transfer, per pair "
                  "(prediction - scratch) / (prediction - no transfer) in the claim's metric "
                  "(statistics.transfer_share), over the pairs: the median with its 95% "
                  "bootstrap interval over pairs, the quartiles, and the pairs where prediction "
                  "gains nothing over no transfer (no share to take).", ""]
        lines += markdown_table(
            ["claim", "reading", "learner", "median share [95% CI]", "quartiles",
             "pairs without gain"],
            [[r["claim"], r["reading"], SHORT[r["learner"]],
              f"{_fmt(r['median'], '.0%')} [{_fmt(r['low'], '.0%')}, {_fmt(r['high'], '.0%')}]",
              f"{_fmt(r['q1'], '.0%')}, {_fmt(r['q3'], '.0%')}",
              f"{r['without_gain']} of {r['pairs']}"] for r in shares])
    if spec.get("dose") is not None:
        lines += dose_lines(comparisons, spec, out_dir, base)
    lines += optimum_lines(summary)
    lines += ["", f"![performance profiles]({(Path(out_dir) / 'profiles.png').relative_to(base)})",
              "", f"![per-pair differences]({(Path(out_dir) / 'differences.png').relative_to(base)})"]
    lines += ["", "## Per pair", "",
              f"Every pair's verdicts: [{PER_PAIR}]({(Path(out_dir) / PER_PAIR).relative_to(base)})"
              " (each claim's means, paired difference, its 95% interval and verdict); every "
              f"condition's means: [{MEANS}]({(Path(out_dir) / MEANS).relative_to(base)})."]
    diag = {(d["pair"], d["reading"], d["learner"]): d for d in record["diagnoses"]}
    fails = [c for c in comparisons if c["verdict"] in (statistics.NOT_REPRODUCED,
                                                          statistics.INCONCLUSIVE)]
    lines += ["", "## Where a claim is not reproduced, and why", ""]
    if not fails:
        lines.append("No claim is not reproduced or inconclusive on any pair.")
    silent = [c for c in comparisons if c["verdict"] not in (
        statistics.REPRODUCED, statistics.NOT_REPRODUCED, statistics.INCONCLUSIVE)]
    if silent:  # both sides one constant (e.g. the first checkpoint in every run), few seeds
        lines += [f"{len(silent)} claim cells have no verdict ("
                  + ", ".join(f"{n} {v}" for v, n in pd.Series(
                      [c["verdict"] for c in silent]).value_counts().items())
                  + f"; the same value on both sides in every seed, or too few seeds): "
                  f"[{PER_PAIR}]({(Path(out_dir) / PER_PAIR).relative_to(base)}) lists "
                  "them.", ""]
    failing_keys = {(c["pair"], c["reading"], c["learner"]) for c in fails}
    ok = [d for k, d in diag.items() if k not in failing_keys]
    typical = {k: float(np.median([d[k] for d in ok])) if ok else float("nan")
               for k in ("wrong_next_state", "wrong_reward")}
    lines.append("Diagnosis (pairs.diagnose): the seed-0 trained agent's predictions for every "
                 "reachable (s, a) of the test task at a first visit, against the truth; the "
                 f"passing pairs' medians in brackets (from {len(ok)} passing pairs).")
    lines.append("")
    for c in fails:
        d = diag.get((c["pair"], c["reading"], c["learner"]), {})
        lines.append(f"- {c['pair']} {c['reading']} {SHORT[c['learner']]}, {c['claim']} "
                     f"{c['verdict']} ({_interval(c['difference'], c['ci_low'], c['ci_high'])}): "
                     f"{explain(d, typical)}.")
    lines.append("")
    return "\n".join(lines)

