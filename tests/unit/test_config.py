"""Every config file fits the schema, and bad values are named, before any run."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from predtransfer.analysis.statistics import MIN_SEEDS
from predtransfer.core.predicates import BOUND, KWIK
from predtransfer.errors import InputError
from predtransfer.run import store
from predtransfer.run.config import validate
from tests.helpers import CONF, ROOT, make_cfg, params


def test_the_default_results_folder_is_not_the_showcase():
    cfg = make_cfg([])
    assert cfg.run.results_dir == "work"
    assert not store.is_showcase(cfg.run.results_dir)
    assert store.is_showcase(ROOT / "results") and store.is_showcase(ROOT / "results" / "x")


def test_every_config_file_fits_the_schema():
    """Each figure composes (its file's keys and types checked against predtransfer/run/config.py)
    and keeps its values: the schema adds types, not values."""
    for name in sorted(p.stem for p in Path(CONF, "figure").glob("*.yaml")):
        cfg = make_cfg([f"figure={name}"])
        assert cfg.figure.name == name and isinstance(cfg.learner.alpha, float)
    assert make_cfg([]).method.abstract_policy.taus == [100, 1000, 10000, 100000]


@pytest.mark.parametrize("override, key", [
    ("figure.methods=[teleport]", "figure.methods"),
    ("run.steps=-5", "run.steps"),
    ("learner.epsilon=1.5", "learner.epsilon"),
    ("learner.alpha=fast", "learner.alpha"),
    ("method.prediction.predicate=sometimes", "method.prediction.predicate"),
    # the optimum the runs are scored against is discounted: value iteration needs gamma < 1
    ("learner.gamma=1.0", "learner.gamma"),
    # a whole number the kernels cannot hold in 64 bits
    ("method.prediction.t_e.q_learning=99999999999999999999", "method.prediction.t_e"),
    ("run.seed=9223372036854775808", "run.seed"),
])
def test_bad_config_values_are_named(override, key):
    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        validate(make_cfg(["figure=fig3", override]))


@pytest.mark.parametrize("overrides,where", [
    (["method.prediction.predictor=mlp"], "method.prediction.predicate"),
    (["method.prediction.t_e.model_based=2"], "method.prediction.t_e.model_based"),
    (["method.prediction.delta=0"], "method.prediction.delta"),
    (["method.prediction.validation_epsilon.q_learning=1.5"],
     "method.prediction.validation_epsilon"),
    (["method.prediction.knownness=maybe"], "method.prediction.knownness"),
    (["method.prediction.knownness=kwik", "method.prediction.n_known=0"],
     "method.prediction.n_known"),
])
def test_the_confident_predicate_refuses_what_it_cannot_do(overrides, where):
    """The network's MLP has no outcomes to count; a model-based t_e above 1 would mix
    predicted and real transitions; delta and epsilon must be probabilities; known-ness is
    one of two, and kwik needs a consistent outcome at least."""
    with pytest.raises(InputError) as e:
        validate(make_cfg(["method.prediction.predicate=confident", *overrides]))
    assert where in str(e.value)


def test_kwik_known_ness_is_the_confident_predicate_s_and_sets_its_params():
    """kwik without the confident predicate would be read by nothing: refused. With it, the
    run's Params carry KWIK and n_known, and not validation_epsilon (its validation is the
    exact test)."""
    with pytest.raises(InputError, match=r"method\.prediction\.knownness"):
        validate(make_cfg(["method.prediction.knownness=kwik"]))
    overrides = ["method.prediction.predicate=confident", "method.prediction.knownness=kwik",
                 "method.prediction.n_known=3"]
    validate(make_cfg(overrides))
    p = params("q_learning", "prediction", _overrides=overrides)
    assert (p.knownness, p.n_known, p.val_epsilon) == (KWIK, 3, 0.0)
    bound = params("q_learning", "prediction", _overrides=overrides[:1])
    assert (bound.knownness, bound.n_known, bound.val_epsilon) == (BOUND, 0, 0.05)


@pytest.mark.parametrize("overrides, where", [
    (["method.prediction.predicate=confident"], "method.prediction.prior"),
    (["figure.predicates=[novel,literal]"], "method.prediction.prior"),
    (["method.prediction.kappa=0"], "method.prediction.kappa"),
    (["method.prediction.prior=beta"], "method.prediction.prior"),
])
def test_the_prior_refuses_what_it_cannot_do(overrides, where):
    """A prior stands for untried pairs, which the novel predicate alone reads it for; its
    strength must be positive."""
    with pytest.raises(InputError) as e:
        validate(make_cfg(["method.prediction.prior=pseudo_counts", *overrides]))
    assert where in str(e.value)
    validate(make_cfg(["method.prediction.prior=pseudo_counts"]))  # alone it is fine


def test_a_read_only_results_folder_is_refused(tmp_path, monkeypatch):
    """(Run as root, as CI is, no folder is read-only: the permission check is stubbed.)"""
    target = tmp_path / "ro"
    target.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == target
                        else real(p, mode))
    with pytest.raises(InputError, match="is not writable"):
        store.check_results_dir(target / "sub")


@pytest.mark.parametrize("overrides, where, problem", [
    (["learner.alpha=0"], "learner.alpha", "must be > 0"),            # an open bound
    (["learner.gamma=0"], None, None),                                 # a closed one: fine
    (["+run.foo=1"], "run.foo", "no such key"),                        # added with +
    (["+env.bogus=1"], "env.bogus", "no such key"),                    # env: its domain's schema
    (["method.abstract_policy.taus=[100,-5]"], "method.abstract_policy.taus", "must be > 0"),
    (["method.abstract_policy.taus=[]"], "method.abstract_policy.taus", "must not be empty"),
    (["figure.learners=[q_learning,q_lerning]"], "figure.learners",
     "unknown value 'q_lerning'"),
    (["env=robot", "figure=fig8", "env.states.range_bins=[1.0,0.3]"], "env.states.range_bins",
     "increasing"),
    (["env=network", "figure=fig9", "env.network.randomise=3"], "env.network.randomise",
     "must be true or false"),
])
def test_every_key_is_checked_by_its_one_declaration(overrides, where, problem):
    """Bounds, choices and unknown keys from the schema's declarations, the env block's by its
    domain's schema; a closed bound admits its end."""
    cfg = make_cfg(overrides)
    if where is None:
        validate(cfg)
        return
    with pytest.raises(InputError) as e:
        validate(cfg)
    assert e.value.where == where and problem in e.value.problem


def test_a_key_added_inside_the_env_block_without_plus_says_how():
    """The env block's keys are its domain's: a new one there (a Gymnasium task's kwargs) is
    added with +, which the one line says, naming the key, not listing every schema key."""
    with pytest.raises(InputError) as e:
        make_cfg(["env=gym_tabular", "env.train.kwargs.foo=1"])
    assert e.value.where == "env.train.kwargs.foo"
    assert "+env.train.kwargs.foo=VALUE" in e.value.problem and "run.seeds" not in str(e.value)
    make_cfg(["env=gym_tabular", "+env.train.kwargs.foo=1"])  # as it says: composed


@pytest.mark.parametrize("overrides, where, says", [
    (["run.seeds=100000000"], "run.seeds", "beyond the limit of 10,000"),
    # 10^12 steps on one worker: 400 MiB + 34 bytes a step, (400 * 2^20 + 34 * 10^12) / 2^30
    # = 0.4 + 31,665.0 = 31,665.4 GiB, against 80% of the 16 GiB the test gives the machine
    (["run.steps=1000000000000", "run.jobs=1"], "run.steps",
     "1 worker of runs of 1,000,000,000,000 steps would hold about 31,665.4 GiB at once, "
     "beyond the limit of 12.8 GiB"),
    # Fig. 3's 6 methods x 2 learners x 40 seeds of 3 x 10^8 (+ 400,000) steps: 1.4 x 10^11
    # agent-steps (and 0.4 + 34 * 3 * 10^8 / 2^30 = 9.9 GiB on one worker: within the limit)
    (["run.steps=300000000", "run.seeds=40", "run.jobs=1"], "run.steps",
     "1.4e+11 agent-steps in all"),
    (["figure=fig9", "env=network", "env.network.nodes=100000"], "env.network.nodes",
     "10,000,000,000 source-destination states"),
])
def test_work_beyond_a_limit_stops_before_anything_is_allocated(overrides, where, says,
                                                                monkeypatch):
    """Each limit, named in one line with how to go past it, and lifted by run.allow_large."""
    from predtransfer.run import config
    monkeypatch.setitem(config.LIMITS, "memory", int(0.8 * 16 * 2 ** 30))
    with pytest.raises(InputError) as e:
        validate(make_cfg(["figure=fig3", *overrides]))
    assert e.value.where == where and says in e.value.problem
    assert "run.allow_large=true" in e.value.problem
    if where != "env.network.nodes":  # (a 100,000-node network is then built to be checked)
        validate(make_cfg(["figure=fig3", *overrides, "run.allow_large=true"]))


def test_every_paper_figure_is_within_the_limits():
    for figure in sorted(p.stem for p in (Path(CONF) / "figure").glob("*.yaml")):
        validate(make_cfg([f"figure={figure}"]))


def test_the_studies_and_the_claims_share_one_fewest_seeds():
    """run.min_seeds (the studies') and --min-seeds's default (the claims') are one value."""
    assert make_cfg([]).run.min_seeds == MIN_SEEDS


@pytest.mark.parametrize("per_method, where, says", [
    ({"q_learnin": {"no_transfer": ["learner.alpha=0.5"]}}, "per_method.q_learnin",
     "unknown learner"),
    ({"q_learning": {"no_transfr": ["learner.alpha=0.5"]}}, "per_method.q_learning.no_transfr",
     "unknown method"),
    ({"q_learning": {"no_transfer": ["run.seeds=3"]}}, "per_method.q_learning.no_transfer",
     "learner.* or method.* key"),
    ({"q_learning": {"no_transfer": ["learner.alhpa=0.5"]}}, "per_method.q_learning.no_transfer",
     "alhpa"),
    ({"q_learning": {"no_transfer": ["learner.alpha=2"]}},
     "per_method.q_learning.no_transfer: learner.alpha", "must be <= 1"),
    ({"model_based": {"prediction": ["method.prediction.predicate=confident",
                                     "method.prediction.predictor=mlp"]}},
     "per_method.model_based.prediction: method.prediction.predicate", "feed-forward"),
])
def test_a_methods_own_values_are_checked_as_the_config_is(per_method, where, says):
    """per_method: each entry names a learner, a method and learner.* / method.* keys, and the
    config it makes passes the checks and rules every config passes, before any run."""
    cfg = make_cfg(["figure=fig3"])
    cfg.per_method = per_method
    with pytest.raises(InputError) as e:
        validate(cfg)
    assert e.value.where == where and says in e.value.problem


def test_a_plain_override_of_a_mapping_says_how_to_set_it():
    with pytest.raises(InputError, match=r"\+\+per_method="):
        make_cfg(["figure=fig3", "per_method={q_learning: {no_transfer: ['learner.alpha=0.5']}}"])
    cfg = make_cfg(["figure=fig3", "++per_method={q_learning: {no_transfer: ['learner.alpha=0.5']}}"])
    validate(cfg)
    assert list(cfg.per_method.q_learning.no_transfer) == ["learner.alpha=0.5"]


def test_every_variant_composes_and_passes_the_checks():
    """Each variant of conf/variant/ (the tuned one's per_method entries included) composes
    with a grid figure and passes validate; under tuned, a condition runs at its own values."""
    from predtransfer.run.conditions import conditions
    for name in sorted(p.stem for p in Path(CONF, "variant").glob("*.yaml")):
        cfg = make_cfg(["figure=fig3", f"variant={name}"])
        validate(cfg)
        assert cfg.variant.name == name
    tuned = make_cfg(["figure=fig3", "variant=tuned"])
    own = dict(o.split("=") for o in tuned.per_method.q_learning.no_transfer)
    (nt,) = [c for c in conditions(tuned)
             if (c["learner"], c["method"]) == ("q_learning", "no_transfer")]
    assert nt["params"]["alpha"] == float(own["learner.alpha"])


@pytest.mark.parametrize("name, says", [
    ("../../results/figures/fig3", "without '/'"), ("../escaped", "without '/'"),
    ("fig3/alpha", "without '/'"), ("/tmp/abs", "without '/'"), ("a\\b", "without '\\\\'"),
    ("..", "plain name"), (".", "plain name"), ("''", "plain name"),
])
def test_a_figure_name_is_one_plain_path_component(tmp_path, name, says):
    """figure.name becomes runs/<name>/ and figures/<name>.png: a name that climbs out (..),
    replaces the folder (absolute) or reaches into another (a separator) is refused before
    any run, and nothing is created."""
    with pytest.raises(InputError, match="figure.name") as e:
        validate(make_cfg([f"figure.name={name}", f"run.results_dir={tmp_path / 'out'}"]))
    assert says in str(e.value)
    assert not (tmp_path / "out").exists()
    validate(make_cfg(["figure.name=fig3_alpha-2.5", f"run.results_dir={tmp_path / 'out'}"]))


def test_a_link_out_of_the_results_folder_is_refused(tmp_path):
    """A link inside run.results_dir (its runs/<figure>, figures/ or cache/) pointing
    elsewhere would have the runs written there; a results folder that is itself a link is
    fine (what is written stays inside the folder it leads to)."""
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    elsewhere.mkdir()
    for link in ("runs/fig3", "figures", "cache/training"):
        (out / link).parent.mkdir(parents=True, exist_ok=True)
        (out / link).symlink_to(elsewhere)
        with pytest.raises(InputError, match="leads outside the folder"):
            validate(make_cfg([f"run.results_dir={out}"]))
        (out / link).unlink()
    validate(make_cfg([f"run.results_dir={out}"]))
    (tmp_path / "linked").symlink_to(out)
    validate(make_cfg([f"run.results_dir={tmp_path / 'linked'}"]))


def test_a_study_s_names_are_plain_path_components(tmp_path):
    with pytest.raises(InputError, match="study.name"):
        validate(make_cfg(["experiment=readings", "study.name=../x",
                           f"run.results_dir={tmp_path}"]))
    with pytest.raises(InputError, match=r"study.readings.a/b"):
        validate(make_cfg(["experiment=readings", "++study.readings={a/b: []}",
                           f"run.results_dir={tmp_path}"]))


def test_run_jobs_is_bounded_by_the_cores_and_by_the_workers_memory(monkeypatch):
    """More workers than cores only wait their turn while each holds a worker's memory:
    refused unless run.allow_large; -1 is every core. 20 workers on a machine of 4 GiB
    (80%: 3.2 GiB) hold at least 20 x 400 MiB = 7.8 GiB before any step: refused by
    memory, named as run.jobs's."""
    from predtransfer.run import config
    monkeypatch.setattr(os, "cpu_count", lambda: 4)
    validate(make_cfg(["run.jobs=4"]))
    validate(make_cfg(["run.jobs=-1"]))
    with pytest.raises(InputError, match="5 workers on 4 cores") as e:
        validate(make_cfg(["run.jobs=5"]))
    assert e.value.where == "run.jobs" and "run.allow_large=true" in e.value.problem
    validate(make_cfg(["run.jobs=5", "run.allow_large=true"]))
    monkeypatch.setattr(os, "cpu_count", lambda: 64)
    monkeypatch.setitem(config.LIMITS, "memory", int(0.8 * 4 * 2 ** 30))
    with pytest.raises(InputError, match="20 workers") as e:
        validate(make_cfg(["run.jobs=20", "run.steps=1000", "run.train_steps=1000"]))
    assert e.value.where == "run.jobs"


@pytest.mark.parametrize("nodes, degree, where, says", [
    (2, 1, "env.network.randomise", "Graph has fewer than four nodes"),  # networkx's reason
    (3, 4, "env.network.degree", "not graphical"),
])
def test_a_network_too_small_for_its_degree_is_one_line(nodes, degree, where, says):
    with pytest.raises(InputError) as e:
        validate(make_cfg(["figure=fig9", "env=network", f"env.network.nodes={nodes}",
                           f"env.network.degree={degree}"]))
    assert e.value.where == where and says in e.value.problem
    if where.endswith("randomise"):  # the Havel-Hakimi graph itself is fine
        validate(make_cfg(["figure=fig9", "env=network", f"env.network.nodes={nodes}",
                           f"env.network.degree={degree}", "env.network.randomise=false"]))


def test_a_read_only_runs_folder_inside_a_writable_results_folder_is_refused(tmp_path,
                                                                            monkeypatch):
    """(As root every folder is writable: the permission check is stubbed, as above.)"""
    runs = store.runs_dir(tmp_path, "fig3")
    runs.mkdir(parents=True)
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == runs
                        else real(p, mode))
    with pytest.raises(InputError, match="runs/fig3 is not writable"):
        validate(make_cfg([f"run.results_dir={tmp_path}"]))


def test_numba_s_disable_jit_is_refused_in_one_line(monkeypatch):
    from predtransfer.errors import check_environment, exit_status
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "1")
    with pytest.raises(InputError, match="NUMBA_DISABLE_JIT"):
        check_environment()
    assert exit_status("x", lambda: None) == 2
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "0")
    check_environment()


def test_one_value_where_a_list_is_wanted_says_how_to_write_the_list():
    with pytest.raises(InputError) as e:
        make_cfg(["method.noisy_prediction.error_rates=0.05"])
    assert e.value.where == "method.noisy_prediction.error_rates"
    assert "write method.noisy_prediction.error_rates=[0.05]" in e.value.problem


_HYDRA_GROUPS = """
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from predtransfer import CONF_DIR
with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
    loader = GlobalHydra.instance().config_loader()
    groups = [g for g in loader.list_groups("") if g != "hydra"]
    print("\\n".join(f"{g}: {', '.join(sorted(loader.get_group_options(g)))}"
                    for g in sorted(groups)))
"""


def test_help_lists_the_groups_and_options_hydra_finds():
    """--help lists the config groups from conf/'s folders (config.group_options), as Hydra's
    own listing (its config loader, on the search path) finds them: in a process of its own,
    whose config store holds no study another test registered."""
    from predtransfer.run.config import group_options, help_page
    hydras = subprocess.run([sys.executable, "-c", _HYDRA_GROUPS], capture_output=True,
                            text=True, check=True, cwd=ROOT).stdout.rstrip("\n")
    assert group_options() == hydras and "experiment: " in hydras
    assert hydras in help_page()


@pytest.mark.parametrize("value, ok", [("cost_of_learning", True), ("backups_per_step", True),
                                       ("final_policy_gap", True), ("cost_of_lerning", False)])
def test_the_objective_is_a_metric_the_runs_report(value, ok):
    cfg = make_cfg(["figure=fig3", f"run.objective={value}"])
    if ok:
        validate(cfg)
    else:
        with pytest.raises(InputError) as e:
            validate(cfg)
        assert e.value.where == "run.objective" and "cost_of_learning" in e.value.problem
