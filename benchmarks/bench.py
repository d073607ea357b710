"""``make bench``: the speed and memory figures of the grid study, MiniGrid, Gymnasium's FrozenLake, the robot and the network, written to results/bench.json
and results/BENCH.md. ``--skip-scaling`` leaves out the joblib scaling (one figure sweep run
with 1 and then 2 jobs, about 35 s), as ``make figures`` does.

Each figure is the best of a few repetitions after a warm-up (compilation is not timed). The
plain-Python reference is the same Q-learning agent the tests check the kernels against.
"""
import json
import os
import random
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from joblib import delayed

from predtransfer.analysis.tables import markdown_table
from predtransfer.core import algorithm as alg
from predtransfer.envs.grid import env as grid
from predtransfer.envs.gym_tabular import env as gt
from predtransfer.envs.minigrid import env as mg
from predtransfer.envs.network import domain as network_domain
from predtransfer.envs.robot import domain as robot_domain
from predtransfer.run import runner
from predtransfer.run.conditions import conditions
from predtransfer.run.config import compose
from predtransfer.run import pool
from predtransfer.run.runner import run_one
from tests.reference_agent import ReferenceAgent

from . import bare_loops

TARGETS = {
    "q_learning_no_transfer_steps_per_s": 20e6,
    "q_learning_prediction_steps_per_s": 5e6,
    # the confident predicate within 2x of the novel predicate's 11 M steps/s
    "q_learning_confident_steps_per_s": 5.5e6,
    "model_based_backups_per_s": 3e6,
    "speedup_over_reference": 30,
    "peak_rss_mb_one_run": 250,
    "joblib_speedup_2_jobs": 1.85,
    "robot_real_time_factor": 1000,
    "kernel_to_bare_loop_no_transfer": 0.6,
    "kernel_to_bare_loop_prediction": 0.6,
    "minigrid_q_learning_no_transfer_steps_per_s": 10e6,
    "minigrid_speedup_over_gymnasium": 1000,
    # a stochastic task on the compiled kernels (its outcomes drawn from the run's stream)
    "frozen_lake_slippery_q_learning_no_transfer_steps_per_s": 5e6,
}


def _params(cfg_overrides):
    cfg = compose(cfg_overrides)
    return cfg, conditions(cfg)


def _timed_task(env, p, steps, ak=None, repeats=3):
    best, counters = np.inf, None
    for _ in range(repeats):
        ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
        ak_run = ak if ak is not None else alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
        t = time.perf_counter()
        _, counters = alg.run_task(env, ek, ak_run, p, steps, 1)
        best = min(best, time.perf_counter() - t)
    return best, counters


def _trained(train_env, p, steps=400000):
    ak = alg.new_agent_knowledge(grid.N_AGENT_STATES * 4, 2, 10.0)
    ek = alg.new_env_knowledge(train_env.next_state.shape[0], 4, 10.0, p.learner)
    alg.run_task(train_env, ek, ak, p, steps, 1)
    return ak


def _cond(learner, method, *extra):
    _, conds = _params([f"figure.learners=[{learner}]", f"figure.methods=[{method}]", *extra])
    return conds[0]


def peak_rss_kb() -> int:
    """This process's peak resident memory (kB), VmHWM: unlike getrusage's ru_maxrss, which
    Linux carries over from the parent through fork and exec (a child of a large process
    would report the parent's size), it starts afresh with the new program."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # not Linux


# A fresh process doing one run, as a joblib worker does: it imports the runner, reads the
# condition (made here, in the benchmark's process) and runs the worker's task (the run, its
# thinned curve and the trained agent's bytes it returns to the driver). Its kernel was
# compiled by the warm-up here first, so what is measured is the run, not numba compiling it.
ONE_RUN = """
import json, sys, time
from predtransfer.core import algorithm as alg
from predtransfer.run import runner
def peak():
    return next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
c = json.loads(sys.stdin.read())
base = peak()
t = time.perf_counter()
runner._task(c, 0, None, None, "bench", "bench-s000", "bench")
dt = time.perf_counter() - t
k = alg.task_kernel(*alg.kernel_key(alg.Params(**c["params"])))
print(base, peak(), dt, sum(k.stats.cache_hits.values()), sum(k.stats.cache_misses.values()))
"""


def one_run_memory(learner="model_based", method="prediction") -> dict:
    """Peak resident memory (VmHWM) of a fresh process doing one full run (training and
    test), with the kernel it runs already compiled (numba's cache), as a sweep's workers
    meet it."""
    cond = _cond(learner, method)
    run_one({**cond, "train_steps": 5, "steps": 5}, 0)  # compiles the kernel, if need be
    out = subprocess.run([sys.executable, "-c", ONE_RUN], input=json.dumps(cond),
                         capture_output=True, text=True, check=True)
    base, peak, dt, hits, misses = out.stdout.split()
    return {"peak_rss_mb_one_run": int(peak) / 1024, "rss_mb_before_run": int(base) / 1024,
            "one_run_wall_s": float(dt), "kernel_cache_hits": int(hits),
            "kernel_cache_misses": int(misses)}


def joblib_scaling(seeds: int = 8, repeats: int = 2) -> dict:
    """Wall time of one figure sweep (Fig. 3, ``seeds`` seeds, full length) with 1 and 2 jobs,
    each the best of ``repeats`` alternating rounds (as every figure here: a round slowed by
    the machine's other work, 15% of a round on this one, moves the ratio by as much).

    The runner's own worker pool (pool.local: the same initializer, so joblib reuses these
    very workers) is started and warmed before timing, as it is in a long sweep."""
    out = {}
    pool.local(2)(delayed(experiment_warm)() for _ in range(2))
    # the figure's kernels compiled and loaded untimed, on the workers (2 jobs) and in this
    # process (1 job: joblib runs the tasks here): from a cold cache the runner would compile
    # them in the first timed sweep, and the one-job time would count loading them
    for jobs in (2, 1):
        cfg, _ = _params(["figure=fig3", "run.seeds=1", "run.steps=500", "run.train_steps=500",
                          f"run.jobs={jobs}", "run.reuse_from=[]"])
        with tempfile.TemporaryDirectory() as tmp:
            cfg.run.results_dir = tmp
            runner.run_figure(cfg)
    for _ in range(repeats):
        for jobs in (1, 2):
            cfg, _ = _params(["figure=fig3", f"run.seeds={seeds}", f"run.jobs={jobs}",
                              "run.reuse_from=[]"])  # timed: every run computed, none copied
            with tempfile.TemporaryDirectory() as tmp:
                cfg.run.results_dir = tmp
                t = time.perf_counter()
                runner.run_figure(cfg)
                name = f"fig3_{seeds}_seeds_wall_s_{jobs}_job{'s' if jobs > 1 else ''}"
                out[name] = min(out.get(name, np.inf), time.perf_counter() - t)
    out["joblib_speedup_2_jobs"] = speedup = (out[f"fig3_{seeds}_seeds_wall_s_1_job"]
                                              / out[f"fig3_{seeds}_seeds_wall_s_2_jobs"])
    # Amdahl's law from the two times: the share f of the one-job time that does not spread
    # (2 jobs take f + (1 - f) / 2 of it), and the speedup it allows n workers
    serial = min(max(2 / speedup - 1, 0.0), 1.0)
    out["serial_fraction"] = serial
    for n in (16, 64):
        out[f"amdahl_speedup_{n}_workers"] = 1 / (serial + (1 - serial) / n)
    return out


def experiment_warm() -> None:
    """Import and load the kernels in a joblib worker."""
    c = _cond("model_based", "prediction")
    run_one({**c, "train_steps": 5, "steps": 5}, 0)


def robot(actions: int = 4000) -> dict:
    """The robot simulator's real-time factor (simulated seconds per wall second; random
    actions, with the four range sensors, the camera and the discretisation after each), and
    the wall time of one full robot run (Fig. 8's prediction condition: training and test)."""
    cfg, conds = _params(["figure=fig8"])
    task = robot_domain.RobotTask(cfg.env, "train")
    rng = random.Random(0)
    t = time.perf_counter()
    for _ in range(actions):
        if task.step(rng.randrange(4))[3]:
            task.sim.reset()
    dt = time.perf_counter() - t
    cond = next(c for c in conds if c["method"] == "prediction")
    run_one({**cond, "train_steps": 5, "steps": 5}, 0)  # compile
    t = time.perf_counter()
    _, summary = run_one(cond, 0)
    return {"robot_real_time_factor": actions * task.spec.action_seconds / dt,
            "robot_one_run_wall_s": time.perf_counter() - t,
            "robot_one_run_actions": summary["training_actions"] + cfg.run.steps}


def network() -> dict:
    """Transmissions per second of each Fig. 9 method over a full run (500,000 transmissions;
    compilation excluded), the prediction method with its feed-forward predictor (5 network
    evaluations per step and a retraining every 1000 steps), the others without one."""
    _, conds = _params(["figure=fig9"])
    out = {}
    for cond in conds:
        if cond["method"] == "abstract_policy" and cond["variant"] != "tau=10000":
            continue
        p = alg.Params(**cond["params"])
        ak, _ = network_domain.train({**cond, "steps": 5}, p, 0)
        network_domain.test({**cond, "steps": 5}, ak, p, 1)  # compile
        ak, _ = network_domain.train(cond, p, 0)
        t = time.perf_counter()
        network_domain.test(cond, ak, p, 1)
        out[f"network_{cond['method']}_transmissions_per_s"] = \
            cond["steps"] / (time.perf_counter() - t)
    return out


LAVA_MAP_20 = "\n".join([  # 20 x 20: walls round, lava pools, start and goal in far corners
    "####################",
    "#S.................#",
    "#..~~~......~~~....#",
    "#..~~~......~~~....#",
    "#..................#",
    "#......~~~~........#",
    "#......~~~~....~~..#",
    "#..............~~..#",
    "#..~~..............#",
    "#..~~.....~~~~~....#",
    "#.........~~~~~....#",
    "#..................#",
    "#....~~~......~~~..#",
    "#....~~~......~~~..#",
    "#..................#",
    "#..~~~~....~~......#",
    "#..........~~......#",
    "#.....~~...........#",
    "#.....~~..........G#",
    "####################"]) + "\n"


def against_bare_loops(train_env, steps: int = 4_000_000, repeats: int = 3) -> dict:
    """The general kernel against bare numba loops of the same update (baseline.py: the same
    random stream and tie-breaking, no counters, options or structs), side by side in one
    process on a 20 x 20 lava map: Q-learning without transfer and with prediction (its
    agent-centric knowledge trained on the training map first). Both must give the very same
    rewards (checked here, and in the tests), so the ratio compares equal work."""
    env = grid.compile_grid(grid.parse_map(LAVA_MAP_20, "lava20"), dict(_params([])[0].env.rewards))
    out = {}
    for method in ("no_transfer", "prediction"):
        p = alg.Params(**_cond("q_learning", method)["params"])
        trained = (_trained(train_env, p) if method == "prediction" else
                   alg.new_agent_knowledge(env.pair.size, 2, 10.0))
        best = {"kernel": np.inf, "bare": np.inf}
        for _ in range(repeats + 1):  # the first round compiles
            ak = alg.AgentKnowledge(**{f: getattr(trained, f).copy()
                                       for f in alg.AgentKnowledge.FIELDS})
            ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
            t = time.perf_counter()
            rewards, _ = alg.run_task(env, ek, ak, p, steps, 1)
            best["kernel"] = min(best["kernel"], time.perf_counter() - t)
            t = time.perf_counter()
            bare_rewards, _ = bare_loops.run(env, p, trained, steps, 1, method)
            best["bare"] = min(best["bare"], time.perf_counter() - t)
            if not np.array_equal(rewards, bare_rewards):
                raise AssertionError(f"bare loop and kernel differ ({method})")
        out[f"q_learning_{method}_lava20_steps_per_s"] = steps / best["kernel"]
        out[f"bare_loop_{method}_lava20_steps_per_s"] = steps / best["bare"]
        out[f"kernel_to_bare_loop_{method}"] = best["bare"] / best["kernel"]
    return out


def minigrid(steps: int = 4_000_000, gym_steps: int = 20_000, repeats: int = 3) -> dict:
    """P1's test layout (DistShift2) compiled, under Q-learning without transfer and with
    prediction (trained in DistShift1), against the same Q-learning agent stepping
    ``gymnasium.make(id)`` itself (its pose read back into the same state index)."""
    cfg, _ = _params(["env=minigrid"])
    e = cfg.env
    tables = {key: mg.compile_layout(mg.load_layout(e[f"{key}_id"], e[f"{key}_seed"]),
                                     e.rewards_kind, dict(e.rewards), e.reading, e.frame)
              for key in ("train", "test")}
    env = tables["test"]
    out = {}
    for method in ("no_transfer", "prediction"):
        p = alg.Params(**_cond("q_learning", method)["params"])
        ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), 10.0)
        if method == "prediction":
            ek = alg.new_env_knowledge(tables["train"].next_state.shape[0], mg.N_ACTIONS, 10.0,
                                       p.learner)
            alg.run_task(tables["train"], ek, ak, p, 100_000, 1)
        best = np.inf
        for _ in range(repeats + 1):  # the first round compiles
            ek = alg.new_env_knowledge(env.next_state.shape[0], mg.N_ACTIONS, 10.0, p.learner)
            run_ak = alg.AgentKnowledge(**{f: getattr(ak, f).copy()
                                           for f in alg.AgentKnowledge.FIELDS})
            t = time.perf_counter()
            alg.run_task(env, ek, run_ak, p, steps, 1, with_events=True)
            best = min(best, time.perf_counter() - t)
        out[f"minigrid_q_learning_{method}_steps_per_s"] = steps / best
    p = alg.Params(**_cond("q_learning", "no_transfer")["params"])
    g = mg.make_gym(e.test_id, e.rewards_kind, dict(e.rewards))
    dims = env.dims
    Q = np.full(env.next_state.shape, 10.0)
    rng = np.random.default_rng(1)

    def index(ended):
        u = g.unwrapped
        return mg.state_index(dims, ended, int(u.agent_pos[1]), int(u.agent_pos[0]),
                              int(u.agent_dir))
    g.reset(seed=int(e.test_seed))
    s = index(0)
    t = time.perf_counter()
    for _ in range(gym_steps):
        a = int(rng.integers(3)) if rng.random() < p.epsilon else int(np.argmax(Q[s]))
        _, r, terminated, truncated, _ = g.step(a)
        s2 = index(int(terminated))
        target = r if terminated else r + p.gamma * Q[s2].max()
        Q[s, a] += p.alpha * (target - Q[s, a])
        if terminated or truncated:
            g.reset(seed=int(e.test_seed))
            s2 = index(0)
        s = s2
    out["minigrid_gymnasium_loop_steps_per_s"] = gym_steps / (time.perf_counter() - t)
    out["minigrid_speedup_over_gymnasium"] = (out["minigrid_q_learning_no_transfer_steps_per_s"]
                                              / out["minigrid_gymnasium_loop_steps_per_s"])
    return out


def gym_tabular(steps: int = 4_000_000, repeats: int = 3) -> dict:
    """conf/env/gym_tabular.yaml's test task (an 8x8 FrozenLake map of Gymnasium's
    generator, 100-step episodes) compiled from Gymnasium, firm and slippery, under Q-learning
    without transfer and with prediction (trained on its training map, the same ice), and
    slippery ice under the model-based learner without transfer."""
    cfg, _ = _params(["env=gym_tabular"])
    e = cfg.env
    out = {}
    for ice in ("firm", "slippery"):
        tasks = {which: gt.compile_task({**e[which], "kwargs": {"is_slippery": ice == "slippery"}},
                                        e.reading, e.time_limit, e.model, f"env.{which}")
                 for which in ("train", "test")}
        env = tasks["test"]
        for learner, method in (("q_learning", "no_transfer"), ("q_learning", "prediction"),
                                ("model_based", "no_transfer")):
            if learner == "model_based" and ice == "firm":
                continue
            p = alg.Params(**_cond(learner, method, "env=gym_tabular")["params"])
            ak = alg.new_agent_knowledge(env.pair.size, len(env.dims), 10.0)
            if method == "prediction":
                ek = alg.new_env_knowledge(tasks["train"].next_state.shape[0], 4, 10.0, p.learner)
                alg.run_task(tasks["train"], ek, ak, p, 100_000, 1)
            n = steps if learner == "q_learning" else steps // 10
            best = np.inf
            for _ in range(repeats + 1):  # the first round compiles
                ek = alg.new_env_knowledge(env.next_state.shape[0], 4, 10.0, p.learner)
                run_ak = alg.AgentKnowledge(**{f: getattr(ak, f).copy()
                                               for f in alg.AgentKnowledge.FIELDS})
                t = time.perf_counter()
                alg.run_task(env, ek, run_ak, p, n, 1)
                best = min(best, time.perf_counter() - t)
            out[f"frozen_lake_{ice}_{learner}_{method}_steps_per_s"] = n / best
    return out


def write_markdown(out: dict, path: Path) -> None:
    rows = []
    for k, v in out.items():
        target = TARGETS.get(k)
        shown = str(v) if isinstance(v, bool) else f"{v:,.2f}"
        rows.append([k, shown, "" if target is None else (
            f"<= {target:,.6g}" if k.startswith("peak") else f">= {target:,.6g}")])
    lines = ["# make bench", "", "Measured by `make bench` on this machine "
             f"({os.cpu_count()} cores); targets from the issues.", "",
             *markdown_table(["measure", "value", "target"], rows)]
    path.write_text("\n".join(lines) + "\n")


def main() -> None:
    cfg, _ = _params([])
    rewards = dict(cfg.env.rewards)  # the grid study's rewards, as conf/env/grid.yaml sets them
    train_env = grid.compile_grid(grid.load_map("train"), rewards)
    test1 = grid.compile_grid(grid.load_map("test1"), rewards)
    out = {}
    steps = 4_000_000

    p = alg.Params(**_cond("q_learning", "no_transfer")["params"])
    _timed_task(test1, p, 1000, repeats=1)
    dt, _ = _timed_task(test1, p, steps)
    out["q_learning_no_transfer_steps_per_s"] = steps / dt

    ref_steps = 100_000
    agent = ReferenceAgent(p, test1.pair.size, len(test1.dims))
    t = time.perf_counter()
    agent.run_task(test1, ref_steps, 1)
    out["reference_python_steps_per_s"] = ref_steps / (time.perf_counter() - t)
    out["speedup_over_reference"] = (out["q_learning_no_transfer_steps_per_s"]
                                     / out["reference_python_steps_per_s"])

    p = alg.Params(**_cond("q_learning", "prediction")["params"])
    ak = _trained(train_env, p)
    _timed_task(test1, p, 1000, ak=ak, repeats=1)
    dt, _ = _timed_task(test1, p, 1_000_000, ak=ak)
    out["q_learning_prediction_steps_per_s"] = 1_000_000 / dt

    p = alg.Params(**_cond("q_learning", "prediction", "method.prediction.predicate=confident")
                   ["params"])
    ak = _trained(train_env, p)
    _timed_task(test1, p, 1000, ak=ak, repeats=1)
    dt, _ = _timed_task(test1, p, 1_000_000, ak=ak)
    out["q_learning_confident_steps_per_s"] = 1_000_000 / dt

    p = alg.Params(**_cond("model_based", "no_transfer")["params"])
    _timed_task(test1, p, 1000, repeats=1)
    dt, counters = _timed_task(test1, p, 400_000)
    out["model_based_steps_per_s"] = 400_000 / dt
    out["model_based_backups_per_s"] = counters[alg.BACKUPS] / dt
    out["model_based_backups_per_step"] = counters[alg.BACKUPS] / 400_000

    out.update(against_bare_loops(train_env))

    out.update(minigrid())
    out.update(gym_tabular())
    out.update(robot())
    out.update(network())
    out.update(one_run_memory())
    out["numba_compiles_once"] = out["kernel_cache_misses"] == 0 and out["kernel_cache_hits"] > 0
    path = Path("results") / "bench.json"
    if "--skip-scaling" not in sys.argv:  # make figures skips it: it reruns a whole sweep twice
        out.update(joblib_scaling())
    elif path.exists():  # keep the last full `make bench`'s scaling, and say so
        earlier = json.loads(path.read_text())["measured"]
        kept = {k: v for k, v in earlier.items() if "job" in k}
        if kept:
            out.update(kept)
            out["joblib_scaling_from_an_earlier_make_bench"] = True

    width = max(map(len, out))
    print(f"{'measure':<{width}}  {'value':>14}  target")
    for k, v in out.items():
        target = TARGETS.get(k)
        met = ""
        if target is not None:
            ok = v <= target if k.startswith("peak") else v >= target
            met = f"{'>=' if not k.startswith('peak') else '<='} {target:,.6g}  " + \
                  ("met" if ok else "NOT MET")
        print(f"{k:<{width}}  {v:>14,.2f}  {met}" if not isinstance(v, bool)
              else f"{k:<{width}}  {str(v):>14}")
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps({"targets": TARGETS, "measured": out}, indent=1))
    write_markdown(out, path.with_name("BENCH.md"))
    print(f"-> {path}, {path.with_name('BENCH.md')}")


if __name__ == "__main__":
    main()
