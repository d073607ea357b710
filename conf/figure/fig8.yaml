# @package _global_
# Fig. 8: the robot's cumulative reward over one hour of simulated time in the test enclosure.
# python -m predtransfer figure=fig8
defaults:
  - override /env: robot
figure:
  name: fig8
  kind: curves
  title: "Simulated robot"
  methods: [no_transfer, shared_features, abstract_policy, prediction]
  controls: [prediction_scratch, compute_matched]  # beyond the paper, as Figs. 3-5
  learners: [model_based]    # Section III-B1: model-based RL with prioritized sweeping
  x_label: "simulated seconds in the test enclosure"
  x_per_step: ${env.robot.action_seconds}
run:
  steps: 7200          # one hour of simulated time: 3600 s / 0.5 s per action (paper)
  train_steps: 72000   # cap on training actions (10 simulated hours) if the 10 solves take longer; paper silent
method:
  prediction:
    t_a: 5             # Section III-B1 (t_e = 1 for the model-based learner, as in the grid)
learner:
  model_based:
    # the absorbing "beacon touched" state has many predecessors (every pose next to it)
    max_predecessors: 512
