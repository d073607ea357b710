# Test enclosure of the simulated robot (paper Fig. 7, right): the training enclosure with the
# beacon moved (the paper: "training and test tasks differ only in the location of goal beacon").
# Format: see train.yaml.
name: test
walls:
  - [0, 0, 4, 0]
  - [4, 0, 4, 2]
  - [4, 2, 2, 2]
  - [2, 2, 2, 4]
  - [2, 4, 0, 4]
  - [0, 4, 0, 0]
# On the north wall, at the far end of the left arm: round the corner, out of the start's sight.
beacon: [0.85, 4, 1.15, 4]
start: [3.5, 1.0, 180]
