# predtransfer. `make figures` and `make test` do all the set-up on a fresh machine.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
FIGURES := fig2,fig3,fig4,fig5,fig6,fig7,fig8,fig9,predicate
# The grid figures again under the authors' code's readings, for the claims' second verdicts.
VARIANT_FIGURES := fig3,fig4,fig5,fig6
# Figs. 3-5 again with every method under its own tuned values (conf/variant/tuned.yaml,
# written by experiments/tuning.yaml), for the claims' third verdicts.
TUNED_FIGURES := fig3,fig4,fig5
# The conditions of the authors' own C# runs, one figure per map (results/reference/authors_csharp_MAP.csv).
AUTHORS_MAPS := $(patsubst results/reference/authors_csharp_%.csv,%,$(wildcard results/reference/authors_csharp_*.csv))
comma := ,
empty :=
AUTHORS_MAP_LIST := $(subst $(empty) $(empty),$(comma),$(strip $(AUTHORS_MAPS)))
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache
# The targets whose job is to write the committed showcase, results/ (figures, tables, claims,
# reference curves); every other command refuses to write there (predtransfer/run/store.py).
figures plots claims bench reference experiments: export PREDTRANSFER_WRITE_SHOWCASE := 1

.PHONY: figures plots claims test test-fast bench reference mutants ray lock clean-results setup experiments

setup: $(STAMP)

# The venv is (re)built when the pins or the package metadata change. Each lock is closed (every
# package it installs pinned, pip and setuptools included: `make lock`), installed with
# --no-deps, and the package without build isolation, so nothing unpinned is installed.
$(STAMP): requirements.lock pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --no-deps -r requirements.lock
	$(PY) -m pip install -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

# The test tools and the extras the tests exercise (launchers, Dask, Optuna) over the runtime.
$(TEST_STAMP): requirements-test.lock $(STAMP)
	$(PY) -m pip install -q --no-deps -r requirements-test.lock
	touch $(TEST_STAMP)

# The locks, made by uv from pyproject.toml's ranges: requirements-ray.lock, every extra, is the
# universe the other two are cut from (so they agree), each kept at its current pins unless
# `make lock UPGRADE=--upgrade`.
LOCK = $(VENV)/bin/uv pip compile -q --python-version 3.11 --custom-compile-command "make lock" \
    $(UPGRADE) pyproject.toml tools/lock.in
lock: $(TEST_STAMP)
	$(LOCK) --all-extras -c requirements-ray.lock -o requirements-ray.lock
	$(LOCK) --extra test -c requirements-ray.lock -o requirements-test.lock
	$(LOCK) -c requirements-ray.lock -o requirements.lock

# Every figure (grid world, robot, network): runs what is not stored yet, draws everything,
# writes the summary tables and the claims (the kernels' speed is `make bench`'s).
figures: $(STAMP)
# One Hydra multirun per variant (and one for the authors' C# conditions, a point per map): one
# process, so kernels load and joblib workers start once. Its figures' runs are one stream
# (cli.run_together), then they are drawn side by side; the summary tables and the claims are
# written at the end.
	@start=$$(date +%s); \
	$(PY) -m predtransfer -m figure=$(FIGURES) run.results_dir=results && \
	$(PY) -m predtransfer -m figure=$(VARIANT_FIGURES) variant=authors_code \
	    run.results_dir=results/variants/authors_code && \
	$(PY) -m predtransfer -m figure=$(TUNED_FIGURES) variant=tuned \
	    run.results_dir=results/variants/tuned && \
	$(PY) -m predtransfer -m figure=authors_csharp variant=authors_code \
	    env.test_map=$(AUTHORS_MAP_LIST) 'figure.name=authors_csharp_$${env.test_map}' \
	    run.results_dir=results/variants/authors_code && \
	$(PY) -m predtransfer.analysis.authors results/variants/authors_code > /dev/null && \
	$(PY) -m predtransfer.analysis.figures results --table-only && \
	$(PY) -m predtransfer.analysis.figures results/variants/authors_code --table-only && \
	$(PY) -m predtransfer.analysis.figures results/variants/tuned --table-only && \
	$(PY) -m predtransfer.analysis.claims results && \
	echo "make figures: $$(( $$(date +%s) - start )) s"

# Every study of experiments/ (beyond the paper's figures): its runs and report into
# results/experiments/NAME/ (results/experiments/readings/READINGS.md, ...), then their index,
# results/experiments/EXPERIMENTS.md.
experiments: $(STAMP)
	@start=$$(date +%s); \
	for f in experiments/*.yaml; do \
	    $(PY) -m predtransfer experiment=$$(basename $$f .yaml) run.results_dir=results/experiments || exit 1; \
	done; \
	$(PY) -m predtransfer.studies.report --index results/experiments && \
	if ! cmp -s results/experiments/tuning/tuned.yaml conf/variant/tuned.yaml; then \
	    cp results/experiments/tuning/tuned.yaml conf/variant/tuned.yaml; \
	    echo "conf/variant/tuned.yaml changed (experiments/tuning.yaml's picks): run make figures"; \
	fi && \
	echo "make experiments: $$(( $$(date +%s) - start )) s"

# Redraw every figure and the summary table from stored results, without running anything.
plots: $(STAMP)
	$(PY) -m predtransfer.analysis.figures results
	$(PY) -m predtransfer.analysis.figures results/variants/authors_code
	$(PY) -m predtransfer.analysis.figures results/variants/tuned
	$(PY) -m predtransfer.analysis.authors results/variants/authors_code > /dev/null
	$(PY) -m predtransfer -m figure=fig2,fig7 run.results_dir=results

# The paper's claims checked against stored results only: results/CLAIMS.md, claims.json.
claims: $(STAMP)
	$(PY) -m predtransfer.analysis.claims results

# Every tier (tests/unit, integration, cli, regression) on every core (pytest-xdist): what CI runs.
# worksteal: a worker that runs out of tests takes queued ones from the other (with the default
# `load` one worker sat idle for the last 150 s of an 800 s fresh suite: docs/testing.md).
test: $(TEST_STAMP)
	$(PY) -m pytest -n auto --dist worksteal

# The unit tier alone, for the edit-test loop (docs/testing.md).
test-fast: $(TEST_STAMP)
	$(PY) -m pytest -n auto --dist worksteal tests/unit

bench: $(STAMP)
	$(PY) -m benchmarks.bench

# Plausible bugs (tests/mutants.yaml) planted one at a time in a copy with a fresh numba cache;
# each must fail the unit tests it names. Prints every mutant's fate and `kill rate: K/N (P%)`,
# and fails below 95%.
mutants: $(TEST_STAMP)
	$(PY) tests/mutation.py

# results/reference/: every curve figure at the reduced size CI reruns (tests/regression/curves.py).
# Regenerate after a change that is meant to move the results, and say why in the commit.
reference: $(TEST_STAMP)
	$(PY) -m tests.regression.curves write results/reference

# Ray (run.backend=ray, hydra/launcher=ray), 240 MB, over the test install; then a figure on a
# local Ray instance and a small Ray multirun are each checked against the local runner, bit
# for bit.
ray: $(TEST_STAMP)
	$(PY) -m pip install -q --no-deps -r requirements-ray.lock
	$(PY) -m pytest tests/cli/test_launchers.py tests/integration/test_backends.py -k ray

clean-results:
	rm -rf results/runs results/cache results/summary.parquet
