# @package _global_
# Fig. 9: cumulative reward in the network routing problem, and (beyond the paper) each
# method's gap to the optimal routing policy over time.
# python -m predtransfer figure=fig9
defaults:
  - override /env: network
figure:
  name: fig9
  kind: curves
  title: "Network routing"
  methods: [no_transfer, shared_features, abstract_policy, prediction]
  learners: [q_learning]    # Section III-C1: Q-learning, alpha 0.2, gamma 0.9 (learner config)
  x_label: "transmissions"
run:
  train_steps: 0      # no training task: the agent-centric learner learns in the same run
  steps: 500000       # paper silent: ~25 visits per (node, destination, neighbour) triple
method:
  prediction:
    predictor: mlp    # one hidden layer of 10 units predicting a hop's reward (paper)
    t_a: 999          # "predictions used after 1000 transmissions": the network trained on > 999
