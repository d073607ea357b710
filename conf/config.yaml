# predtransfer's primary config. One figure of the paper = env + learner + methods + variant
# + seeds. Run:  python -m predtransfer figure=fig3   (README: sweeps; experiment=NAME: a study)
defaults:
  - predtransfer_schema  # the keys and their types (predtransfer/run/config.py); values are here
  - _self_               # first after it, so a figure may override run.* (the robot's run lengths)
  - env: grid            # the environment family and its maps
  - learner: tabular     # environment-centric learners' hyperparameters
  - method: default      # every transfer method's hyperparameters
  - figure: fig3         # which paper figure: picks test map, methods, learners, plot
  - variant: paper       # paper (default) or the authors' code's readings (authors_code)
  - experiment: null     # a study of experiments/ (experiment=readings, ...): last, so it may override the rest
  # Hydra writes nothing into the current folder: no job log file (the runs print their
  # progress), no .hydra/ copy of the config (each figure's manifest.json keeps the resolved
  # config its runs were made with); a multirun's multirun.yaml goes under the results folder.
  - override hydra/job_logging: stdout

run:
  seeds: 20              # seeds per condition (the paper showed single runs)
  root_seed: 2018        # every run's seed is spawned from this with numpy's SeedSequence
  train_steps: 400000    # Section III-A: 400,000 steps in the training map
  steps: 400000          # steps in the test map (Fig. 6 text: "over 400000 steps")
  jobs: -1               # joblib workers (-1: all cores; more than the cores only with allow_large)
  # Where the runs compute (predtransfer/run/pool.py): loky, this machine's processes; dask or
  # ray, a cluster through joblib's own backend for it, at address (null: a local cluster of
  # jobs workers). Results are the same on each; workers return runs, the driver stores them.
  backend: loky
  address: null
  results_dir: work      # runs/, summary.parquet, figures/ go here; results/ (the committed showcase) is make figures' alone
  curve_points: 1000     # stored points per curve (plus exact minimum and zero crossing)
  # The optimum as yardstick (tabular tasks whose true tables are known): the greedy policy of
  # the learner's Q, at this many steps of the test (policy_spacing), its exact
  # reward per step from the start (the curve's slope) against value iteration's policy's
  # (the run's gamma). Ties go to the first action: a deterministic policy's gain is exact.
  # epsilon-optimal: within epsilon_optimal x (optimal - random policy's reward per step): 1%
  # of what learning can gain.
  policy_checkpoints: 100
  # ours: log-spaced checkpoints, the first at 1/4000 of the run (100 steps of 400,000), so an
  # epsilon-optimal policy reached in the first few thousand steps is timed, not rounded up to
  # the even spacing's first checkpoint at 4,000 (even: every 1% of the test)
  policy_spacing: log
  epsilon_optimal: 0.01
  bootstrap: 2000        # bootstrap resamples for the 95% bands and intervals
  min_seeds: 5           # a study's verdict on fewer seeds is "too few seeds" (statistics.MIN_SEEDS says why 5)
  recompute: false       # true: rerun this figure's runs even if stored (e.g. after a code change)
  # What a figure's run returns to a Hydra sweeper (hydra/sweeper=optuna: docs/running.md): this
  # summary metric's mean over the figure's runs; sweep one method (figure.methods=[ONE]).
  objective: cost_of_learning
  allow_large: false     # true: past the limits on seeds, steps, map and network sizes (run/config.py LIMITS)
  # Other results folders (globs, from the current directory) whose stored runs this one may
  # copy instead of computing: the same run id (the hash of everything that shapes a run, its
  # labels included), made by this very commit of a clean checkout, checked against its
  # checksums. Ours: results/ and work/ and the folders two levels in (results/experiments/<study>,
  # results/variants/<variant>), so make experiments reuses make figures' runs and its studies
  # each other's. [] turns it off.
  reuse_from: [results, "results/*/*", work, "work/*/*"]

hydra:
  # --help: the config groups, every key with its one line from the schema (run/config.py's
  # dataclasses, through the resolver predtransfer_keys), the other entry points
  help:
    app_name: predtransfer
    template: |
      python -m predtransfer figure=NAME [key=value ...]     one paper figure's runs and plot
      python -m predtransfer experiment=NAME [key=value ...] a study of experiments/
      python -m predtransfer -m KEY=A,B ...                  a sweep (Hydra multirun)

      == Config groups (group=option) ==
      ${predtransfer_groups:}

      == Keys (key=value; the values are conf/config.yaml's and the groups') ==
      ${predtransfer_keys:}
        env.*: the environment family's own keys, conf/env/NAME.yaml (--cfg job shows them)

      == Other commands ==
        python -m predtransfer.analysis.figures DIR             redraw DIR's figures and tables from its stored runs
        python -m predtransfer.analysis.claims DIR [--min-seeds N]  check the paper's claims against DIR's runs
        python -m predtransfer.studies.report FOLDER            redraw a stored study's report
        python -m predtransfer.envs.grid.generate --seed N --out DIR  a seeded train/test map pair
        make figures | plots | claims | experiments | test      (README.md)

      --cfg job: the composed config; --hydra-help: Hydra's own flags.
  callbacks:
    check_sweep:         # every sweep point composed and checked before the first one runs
      _target_: predtransfer.cli.CheckSweep
  output_subdir: null
  run:
    dir: .
  sweep:
    # in the folder holding every sweep point's results folder (cli.CheckSweep finds it)
    dir: ${oc.env:PREDTRANSFER_SWEEP_ROOT,${run.results_dir}}/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: .
