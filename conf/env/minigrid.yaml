# MiniGrid (Farama) through Gymnasium: a fixed layout is a Gymnasium id plus the reset seed
# that fixes it, compiled once from the real environment into tables (predtransfer/envs/minigrid/env.py;
# tests/unit/test_minigrid.py replays the real environment against them). Used by experiments/minigrid.yaml.
family: minigrid
domain: predtransfer.envs.minigrid.domain   # the module that runs it (predtransfer/envs/__init__.py)
train_id: MiniGrid-DistShift1-v0
train_seed: 0
test_id: MiniGrid-DistShift2-v0
test_seed: 0
# nodeath: lava passable at rewards.lava (MiniGrid's own NoDeath wrapper), the grid study's
# rewards | native: MiniGrid's own (1 - 0.9 t / max_steps on success, lava ends the episode).
# Both truncate at the environment's max_steps.
rewards_kind: nodeath
rewards:            # nodeath only; the grid world's values (conf/env/grid.yaml) but lava's
  open: -0.01       # a turn, or a step onto open floor
  wall: -0.1        # a forward move into something that blocks (no movement)
  # a step into lava (the agent lives on). At the grid's -1 a lava shortcut is optimal under
  # gamma 0.9 (the optimal policy of P1 walks through lava), so "avoids lava" could not be
  # what transfer teaches. -10 makes a lava step suboptimal in every layout, whatever its
  # shape: it is worth at most lava + gamma x goal = -10 + 9 = -1, below turning in place for
  # ever (open / (1 - gamma) = -0.1), which any state can do (tests/unit/test_minigrid.py
  # checks that the optimal policy of every study layout steps into no lava).
  lava: -10.0
  goal: 10.0        # reaching the goal; the episode ends
# The agent-centric state, from the agent's egocentric view: front | front_left_right |
# front_compass (the front cell and the heading: closest to the paper's agent)
reading: front
# ego: the predictor records a move in the agent's own frame (forward, sideways, turn) and
# rotates it by the heading | map: the paper's map-frame change (dx, dy, turn)
frame: ego
