# Grid world navigation, paper Section III-A. Maps: shipped names (predtransfer/envs/grid/maps) or paths.
family: grid
domain: predtransfer.envs.grid.domain   # the module that runs it (predtransfer/envs/__init__.py)
train_map: train
test_map: test1
rewards:           # Section III-A: reward of moving into each element
  open: -0.01
  wall: -0.1       # and no movement
  lava: -1.0
  goal: 10.0       # then the agent is back at the start
# The goal move's transition: restart (paper: "teleported the agent back to the start state";
# the authors' code, World.cs EgoAlloGridWorld, the same: s' is the start) | absorbing (s' a
# terminal goal cell of value 0; the predictor then records the step into the goal)
goal: restart
# The training task's actions: same (the paper) | mirrored (each action has the opposite
# effect: up <-> down, left <-> right; the dose-response study's farthest training task, where
# every learned consequence is another action's)
train_actions: same
