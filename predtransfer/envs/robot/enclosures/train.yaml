# Training enclosure of the simulated robot (paper Fig. 7, left). Metres; headings in degrees,
# anticlockwise from +x. A 4 m x 4 m L: the 2 m x 2 m square at the top right is cut away.
# walls: segments [x1, y1, x2, y2]; every end must meet another wall's end (a closed outline).
# beacon: a segment lying along one wall. start: [x, y, heading].
name: train
walls:
  - [0, 0, 4, 0]
  - [4, 0, 4, 2]
  - [4, 2, 2, 2]
  - [2, 2, 2, 4]
  - [2, 4, 0, 4]
  - [0, 4, 0, 0]
# On the west wall, at the far end of the bottom arm: straight ahead of the start.
beacon: [0, 0.85, 0, 1.15]
# East end of the bottom arm, facing west.
start: [3.5, 1.0, 180]
