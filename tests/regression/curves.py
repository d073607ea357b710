"""Reference curves and the regression check CI runs against them.

``python -m tests.regression.curves write [results/reference]`` (``make reference``) reruns
every case (each curve figure, and the grid figures under the authors' code's variant) at the
reduced size below (the size CI can afford) and writes results/reference/<case>.json: per
condition, the mean and seed-to-seed standard deviation of each summary metric, and the mean cumulative-reward curve with its 95% bootstrap band and its
standard deviation at REFERENCE_POINTS steps, with the command and git commit that made it.

Case names after the folder write or check those cases alone (``write results/reference
minigrid_P1``). ``python -m tests.regression.curves check`` (and tests/regression/test_curves.py) reruns them at the
same size and seeds and compares. The rule: a value passes when it is within TOLERANCE_SE
standard errors of the reference mean, the standard error being the reference's seed-to-seed
standard deviation / sqrt(number of seeds), plus a floor of FLOOR_REL * (1 + |reference|) for
values that do not vary over seeds. The same code gives bit-identical numbers, so anything
beyond the floor is a change; the seed spread sets how large a change must be to count as a
shift of the curve rather than noise-level arithmetic (a changed summation order, say).
"""
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from predtransfer.analysis.statistics import bootstrap_mean_ci
from predtransfer.run import runner, store
from predtransfer.run.config import compose, validate

# The reduced size: fewer seeds everywhere, shorter test tasks (training is kept whole, so the
# transferred knowledge is the real one). One list per environment family.
REDUCED = {
    # (abstract policy's tuning runs only pick the tau a figure shows: none here, so each
    # tau's runs are checked, as before tuning existed)
    "common": ["run.seeds=5", "run.curve_points=200", "run.bootstrap=200", "run.jobs=2",
               "method.abstract_policy.tuning_share=0"],
    "grid": ["run.steps=50000"],
    "robot": ["run.steps=1800"],        # 15 simulated minutes
    "network": ["run.steps=100000"],
    "minigrid": ["run.steps=50000"],
}
CURVE_FIGURES = ("fig3", "fig4", "fig5", "fig6", "fig8", "fig9", "predicate")
# The checked cases: every curve figure, and the grid figures again under the authors' code's
# variant (as `make figures` runs them for the claims' second verdicts). Name -> (figure,
# overrides); each case's reference is results/reference/<name>.json.
AUTHORS_CODE = "authors_code"
# MiniGrid's P1 (DistShift1 -> DistShift2, experiments/minigrid.yaml) under the study's
# settings, the five methods of that study.
MINIGRID_P1 = ("env=minigrid", "env.train_id=MiniGrid-DistShift1-v0", "env.train_seed=0",
               "env.test_id=MiniGrid-DistShift2-v0", "env.test_seed=0", "run.train_steps=100000",
               "figure.methods=[no_transfer,shared_features,abstract_policy,prediction,"
               "prediction_scratch]", "figure.name=minigrid_P1")
CASES = {**{f: (f, ()) for f in CURVE_FIGURES},
         **{f"{f}_{AUTHORS_CODE}": (f, (f"variant={AUTHORS_CODE}",))
            for f in ("fig3", "fig4", "fig5", "fig6")},
         "minigrid_P1": ("transfer", MINIGRID_P1)}
FAMILY = {"fig8": "robot", "fig9": "network", "minigrid_P1": "minigrid"}
METRICS = ("cost_of_learning", "step_of_minimum", "convergence_step", "asymptotic_slope",
           "final_cumulative_reward", "prediction_accuracy", "gap_to_optimal", "lava_deaths",
           "episodes_to_first_success", "final_policy_gap", "epsilon_optimal_step")
REFERENCE_POINTS = 200
TOLERANCE_SE = 3.0
FLOOR_REL = 1e-9
BOOTSTRAP_SEED = 7


def overrides(case: str, extra=()) -> list:
    figure, base = CASES[case]
    family = FAMILY.get(case, FAMILY.get(figure, "grid"))
    return [f"figure={figure}", *REDUCED["common"], *REDUCED[family], *base, *extra]


def run(case: str, results_dir, extra=()) -> dict:
    """Run a case at the reduced size into results_dir; returns its reference record."""
    # computed, never copied from a stored run (run.reuse_from): the check is of the code
    cfg = compose(overrides(case, [*extra, f"run.results_dir={results_dir}",
                                   "run.reuse_from=[]"]))
    validate(cfg)
    runner.run_figure(cfg)
    record = summarise(store.runs_dir(results_dir, cfg.figure.name), int(cfg.run.steps))
    record.update(case=case, overrides=overrides(case, extra),
                  command=f"python -m predtransfer {' '.join(overrides(case, extra))}",
                  git_commit=store.git_commit())
    return record


def summarise(directory: Path, steps: int) -> dict:
    """Per condition: metric means and sds; the mean curve, its band and sd at fixed steps."""
    summary = store.load_summary(directory)
    curves = store.load_curves(directory)
    at = np.unique(np.linspace(0, steps, REFERENCE_POINTS + 1).round().astype(int))
    conditions = []
    for (learner, method, variant), g in summary.groupby(["learner", "method", "variant"],
                                                         sort=True):
        metrics = {}
        for m in (m for m in METRICS if m in g):
            values = g[m].astype(float).dropna().to_numpy()
            if len(values) == len(g):
                metrics[m] = {"mean": float(values.mean()), "sd": float(values.std(ddof=1))}
        c = curves[(curves.learner == learner) & (curves.method == method)
                   & (curves.variant == variant) & curves.step.isin(at)]
        table = c.pivot_table(index="seed", columns="step", values="cumulative_reward")
        mean, lo, hi = bootstrap_mean_ci(table.to_numpy(), 200, BOOTSTRAP_SEED)
        conditions.append({
            "learner": learner, "method": method, "variant": variant, "n_seeds": len(g),
            "metrics": metrics,
            "curve": {"step": table.columns.tolist(), "mean": mean.tolist(),
                      "sd": table.std(ddof=1).tolist(), "lo": lo.tolist(), "hi": hi.tolist()}})
    return {"conditions": conditions}


def _within(new, mean, sd, n) -> bool:
    return abs(new - mean) <= TOLERANCE_SE * sd / np.sqrt(n) + FLOOR_REL * (1 + abs(mean))


def compare(reference: dict, new: dict) -> list:
    """One message per value outside the tolerance (none: the rerun matches the reference)."""
    failures = []
    fig = reference["case"]
    ref_conds = {(c["learner"], c["method"], c["variant"]): c for c in reference["conditions"]}
    new_conds = {(c["learner"], c["method"], c["variant"]): c for c in new["conditions"]}
    for key in sorted(set(ref_conds) ^ set(new_conds)):
        failures.append(f"{fig} {' '.join(k for k in key if k)}: condition "
                        f"{'missing' if key in ref_conds else 'not in the reference'}")
    for key in sorted(set(ref_conds) & set(new_conds)):
        ref, cur = ref_conds[key], new_conds[key]
        name = f"{fig} {' '.join(k for k in key if k)}"
        n = ref["n_seeds"]
        for m, r in ref["metrics"].items():
            if m not in cur["metrics"]:
                failures.append(f"{name}: metric {m} missing")
            elif not _within(cur["metrics"][m]["mean"], r["mean"], r["sd"], n):
                failures.append(f"{name}: {m} {cur['metrics'][m]['mean']:.6g} vs reference "
                                f"{r['mean']:.6g} (tolerance {TOLERANCE_SE:g} SE = "
                                f"{TOLERANCE_SE * r['sd'] / np.sqrt(n):.3g})")
        rc, cc = ref["curve"], cur["curve"]
        if rc["step"] != cc["step"]:
            failures.append(f"{name}: curve steps differ")
            continue
        bad = [i for i, (x, mu, sd) in enumerate(zip(cc["mean"], rc["mean"], rc["sd"]))
               if not _within(x, mu, sd, n)]
        if bad:
            i = bad[0]
            failures.append(f"{name}: cumulative reward curve off at {len(bad)} of "
                            f"{len(rc['step'])} points, first at step {rc['step'][i]}: "
                            f"{cc['mean'][i]:.6g} vs reference {rc['mean'][i]:.6g}")
    return failures


def reference_path(reference_dir, case) -> Path:
    return Path(reference_dir) / f"{case}.json"


def write(reference_dir="results/reference", cases=tuple(CASES)) -> None:
    Path(reference_dir).mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            record = run(case, tmp)
            store.atomic_write(reference_path(reference_dir, case),
                               lambda p: p.write_text(json.dumps(record, indent=0)))
            print(f"[{case}] reference -> {reference_path(reference_dir, case)}")


def check(reference_dir="results/reference", cases=tuple(CASES)) -> list:
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            reference = json.loads(reference_path(reference_dir, case).read_text())
            failures += compare(reference, run(case, tmp))
    return failures


if __name__ == "__main__":
    action = sys.argv[1] if len(sys.argv) > 1 else "check"
    where = sys.argv[2] if len(sys.argv) > 2 else "results/reference"
    chosen = tuple(sys.argv[3:]) or tuple(CASES)  # some cases only: their names after the folder
    unknown = [c for c in chosen if c not in CASES]
    if action not in ("write", "check") or unknown:
        known = f" (unknown case: {unknown[0]}; cases: {', '.join(CASES)})" if unknown else ""
        sys.exit(f"usage: python -m tests.regression.curves write|check [folder [case ...]]{known}")
    if action == "write":
        write(where, chosen)
    else:
        problems = check(where, chosen)
        print("\n".join(problems) or "regression check: every figure matches its reference")
        sys.exit(1 if problems else 0)
