# Any Gymnasium task with Discrete spaces and an enumerable model (toy_text's P, or a hook:
# env.model), compiled into tables (predtransfer/envs/gym_tabular/env.py; the tests replay
# every state and action through Gymnasium's own step). Shipped readings: FrozenLake,
# CliffWalking, Taxi (predtransfer/envs/gym_tabular/readings.py). Run with figure=transfer:
# python -m predtransfer env=gym_tabular figure=transfer env.test.kwargs.is_slippery=true
# Taxi (its own arguments, so FrozenLake's is_slippery taken out):
# python -m predtransfer env=gym_tabular figure=transfer env.reading=taxi env.train.id=Taxi-v4
#   env.test.id=Taxi-v4 env.train.map_size=0 env.test.map_size=0 '~env.train.kwargs.is_slippery'
#   '~env.test.kwargs.is_slippery'
family: gym_tabular
domain: predtransfer.envs.gym_tabular.domain   # the module that runs it (predtransfer/envs/__init__.py)
# ours: two 8x8 maps of Gymnasium's own generator from different seeds (training 1, test 2),
# firm ice (is_slippery: true for Gymnasium's slippery ice, each move 1/3 intended, 1/3 to
# each side)
train:
  id: FrozenLake-v1
  kwargs: {is_slippery: false}
  map_size: 8
  map_seed: 1
  map_p: 0.8          # Gymnasium's default share of frozen tiles
test:
  id: FrozenLake-v1
  kwargs: {is_slippery: false}
  map_size: 8
  map_seed: 2
  map_p: 0.8
reading: frozen_lake  # the four neighbouring tiles: the grid world's agent-centric state
# null: the id's own max_episode_steps (FrozenLake-v1: 100; Taxi-v4: 200; CliffWalking-v1:
# none), so episodes end as Gymnasium's do; 0: none (the agent restarts only at a terminal state)
time_limit: null
# Rewards are the task's own (shaped ones through its kwargs: FrozenLake's reward_schedule).
# auto (ours): a task with no negative reward (FrozenLake: 1 at the goal, else 0) has a
# cumulative reward that never falls, so the paper's cost of learning (its lowest point)
# would be 0 for every learner; its test curve is drawn against a random walk instead, each
# step's reward less the uniform random policy's reward a step in the test task (exact:
# core/optimality.py), so the cost of learning is the largest deficit to a random walk and
# the zero crossing the step learning has paid it back. Other tasks' curves are their own.
baseline: auto
model: null           # module:function(unwrapped env) -> (P, initial distribution); null: toy_text's own
