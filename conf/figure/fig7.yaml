# @package _global_
# Fig. 7: the robot's training and test enclosures to scale, with the discretisation grid and a
# sample trajectory of the trained agent (transfer by prediction, seed 0): Fig. 8's setting.
# python -m predtransfer figure=fig7
defaults:
  - fig8
  - _self_
figure:
  name: fig7
  kind: enclosures
  title: "Simulated robot: training and test enclosures"
  methods: [prediction]      # the method whose trained agent is drawn
