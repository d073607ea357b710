# @package _global_
# Not a paper figure: the four methods of Figs. 3-5 on whatever env the command line or a
# study (experiments/, kind: pairs) gives; each pair of a study names it after itself.
figure:
  name: transfer
  kind: curves
  title: "Transfer"
  methods: [no_transfer, shared_features, abstract_policy, prediction]
  learners: [q_learning, model_based]
