# @package _global_
# Fig. 2: the training map and the three test maps, in the paper's colours. No runs.
# python -m predtransfer figure=fig2
figure:
  name: fig2
  kind: maps
  title: "Grid world environments"
  maps: [train, test1, test2, test3]
  methods: []
  learners: []
