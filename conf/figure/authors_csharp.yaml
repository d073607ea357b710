# @package _global_
# The authors' own C# program beside variant=authors_code: the conditions of their runs in
# results/reference/authors_csharp_<map>.csv (10 seeds each; README.md beside them; their t_e,
# which predtransfer/analysis/authors.py checks against the stored runs', is the variant's).
# make figures runs one per map, named authors_csharp_<map>:
# python -m predtransfer figure=authors_csharp variant=authors_code env.test_map=test2 figure.name=authors_csharp_test2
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
