# @package _global_
# Beyond the paper's figures: prediction errors the agent-centric counts can see. In the
# training task, with probability p each consequence the agent-centric system records is a
# random one (drawn as Fig. 6's errors are); the test task is learned with that predictor,
# in grid world test environment 1, beside no transfer. Fig. 6's errors, drawn at query time,
# leave the counts clean. python -m predtransfer figure=sensing
figure:
  name: sensing
  kind: curves
  title: "Sensing errors in training, grid world"
  methods: [no_transfer, sensing_prediction]
  learners: [q_learning, model_based]
env:
  test_map: test1
