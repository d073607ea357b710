# @package _global_
# Beyond the paper's figures: the three readings of the knowledge transfer predicate (eq. 3) in
# grid world test environment 1: novel (Section II's example: T_a > t_a and T_e < t_e, our
# default), literal (eq. 3 as printed, and the sentence after it: T_e > t_e) and the authors' code's.
# python -m predtransfer figure=predicate
figure:
  name: predicate
  kind: curves
  title: "Readings of the knowledge transfer predicate, grid world"
  methods: [no_transfer, prediction]
  learners: [q_learning, model_based]
  predicates: [novel, literal, authors_code]
env:
  test_map: test1
