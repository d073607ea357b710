# Grid world navigation, paper Section III-A. Maps: shipped names (predtransfer/maps) or paths.
family: grid
train_map: train
test_map: test1
rewards:           # Section III-A: reward of moving into each element
  open: -0.01
  wall: -0.1       # and no movement
  lava: -1.0
  goal: 10.0       # then the agent is back at the start
