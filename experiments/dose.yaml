# @package _global_
# Question: where does transfer come from? Transfer's dose-response: the training length
# against the training task's distance from the test task, test map 1, both learners, 10
# seeds, no transfer, prediction and prediction learned in the test task alone (scratch);
# designed before any run. The distances: the test map itself; it without lava; it at another
# wall density (half its interior walls open); it with every action's effect mirrored (up <->
# down, left <-> right: every learned consequence is another action's). The doses: 0 (no
# training: prediction is scratch), 10^2 ... 10^5 and the paper's 4 x 10^5 training steps.
study:
  question: >-
    How does the share of prediction's gain that is transfer grow with the training length,
    and how far from the test task may the training task be: is Q-learning's share zero at
    every length, and where does the model-based learner's share come from?
  kind: pairs
  figure: transfer
  overrides:
    - run.seeds=10
    - env.test_map=test1
    - figure.methods=[no_transfer,prediction]
    - figure.controls=[prediction_scratch]
  dose:
    key: run.train_steps
    label: training steps
    values: [0, 100, 1000, 10000, 100000, 400000]
    lines:
      same: [env.train_map=test1]
      no_lava: [env.train_map=test1_nolava]
      sparse_walls: [env.train_map=test1_sparse]
      mirrored: [env.train_map=test1, env.train_actions=mirrored]
  claims:
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning below no transfer's (the paper's G1)"}
    beats_scratch: {better: prediction, than: prediction_scratch, metric: cost_of_learning, share_over: no_transfer,
                    text: "the trained predictor lowers it below the same predictor learned in the test task alone: the share of the gain that is transfer"}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/dose; make experiments: results/experiments
