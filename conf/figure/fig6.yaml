# @package _global_
# Fig. 6: prediction errors in grid world test environment 1, beside no transfer.
# python -m predtransfer figure=fig6
figure:
  name: fig6
  kind: curves
  title: "Prediction errors, grid world"
  methods: [no_transfer, noisy_prediction]
  learners: [q_learning, model_based]   # the paper does not say which learner; we show both
env:
  test_map: test1
