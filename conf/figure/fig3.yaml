# @package _global_
# Fig. 3: cumulative reward in grid world test environment 1.
# python -m predtransfer figure=fig3
figure:
  name: fig3
  kind: curves
  title: "Grid world"
  methods: [no_transfer, shared_features, abstract_policy, prediction]
  # beyond the paper, prediction's controls: the predictor learned in the test task alone, and
  # no transfer given prediction's value updates a step (run/conditions.py)
  controls: [prediction_scratch, compute_matched]
  learners: [q_learning, model_based]
env:
  test_map: test1
