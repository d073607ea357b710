# @package _global_
# The authors' own C# program beside variant=authors_code on test map 1: the conditions of their
# runs in results/reference/authors_csharp_test1.csv (10 seeds each; README.md beside it).
# Their model-based prediction runs used t_e = 1, which the command line must give, since the
# variant (composed after this file) sets their GUI's 1000 (predtransfer/analysis/authors.py
# checks the stored runs' t_e against the CSV's):
# python -m predtransfer figure=authors_csharp variant=authors_code method.prediction.t_e.model_based=1
figure:
  name: authors_csharp
  kind: curves
  title: "Grid world: the authors' C# program and variant=authors_code"
  methods: [no_transfer, prediction]
  learners: [q_learning, model_based]
env:
  test_map: test1
run:
  seeds: 10                 # as many as the authors' program was run with
