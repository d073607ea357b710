# Simulated robot navigation, paper Section III-B: a pymunk model of the iRobot Create in a
# 4 m x 4 m L-shaped enclosure (predtransfer/envs/robot/enclosures: shipped names or paths to your own).
# Values the paper gives are marked (paper); the robot values of createsim, the MATLAB simulator the paper used, (createsim);
# the rest are our choices, each with its reason.
family: robot
domain: predtransfer.envs.robot.domain   # the module that runs it (predtransfer/envs/__init__.py)
train_map: train
test_map: test
rewards:               # (paper)
  collision: -0.1      # an action that drives into a wall
  step: -0.05          # any other action
  beacon: 10.0         # touching the beacon; then the robot is put back at its start pose
robot:
  radius: 0.17                  # m: the Create's 34 cm body (createsim: 0.16-0.2)
  wheelbase: 0.258              # m (createsim)
  max_wheel_speed: 0.5          # m/s (createsim's clamp)
  mass: 2.5                     # kg, about the Create's; only the drive's response depends on it
  dt: 0.025                     # s, physics step: contacts pushed into a wall overlap it by < 1 cm (3 cm at 0.05 s); 1.25 cm of travel per step, no tunnelling
  action_seconds: 0.5           # s per action: forward at 0.5 m/s then moves 0.25 m, ~one 0.27 m cell
  turn_degrees: 45              # a turn action turns one heading bin (360 / 8); needs 0.2 m/s wheel speeds
  range_max: 3.0                # m, range sensors' reach, measured from the body's edge (createsim)
  camera_half_angle_degrees: 60 # camera field of view +-60 degrees (createsim)
  camera_range: 6.0             # m (createsim)
  touch_distance: 0.01          # m: within 1 cm of the beacon counts as touching it
  collision_slop: 0.002         # m: pymunk's allowed overlap, set for metres (its default 0.1 suits pixels)
states:
  nx: 15                        # environment-centric x, y, heading bins (paper)
  ny: 15
  n_headings: 8
  # Agent-centric ranges in 3 bins: < 0.3 m (one forward move would hit: 0.25 m), 0.3-1 m
  # (a few moves of room), > 1 m (open). Few bins keep 3^4 * 2 = 162 agent-centric states,
  # so t_a = 5 experiences per (d, a) accumulate in training.
  range_bins: [0.3, 1.0]
# Touching the beacon: restart (paper: "relocated to the start state": s' is the start pose) |
# absorbing (s' a terminal state of value 0; the predictor records the pose it touched from)
goal: restart
training_solves: 10             # training ends when the beacon has been touched 10 times (paper)
reward_tolerance: 0.025         # prediction accuracy: r^ within half the step/collision gap of r
