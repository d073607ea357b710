# @package _global_
# The mechanism study (experiments/mb_mechanism.yaml) again on MiniGrid, where the model-based
# learner with prediction also ends worse than no transfer (MINIGRID.md): its readings as
# they are there, on the MiniGrid study's pairs and protocol (experiments/minigrid.yaml).
defaults:
  - override /env: minigrid
study:
  question: >-
    Does the change that removes the model-based learner's final-policy harm on the grid
    worlds (exploration) remove it on MiniGrid too, and do the others still not?
  kind: pairs
  figure: transfer
  overrides:
    - env=minigrid
    - run.seeds=20
    - run.train_steps=100000
    - run.steps=100000
    - figure.methods=[no_transfer,prediction]
    - figure.learners=[model_based]
    - figure.controls=[]
  pairs:   # the MiniGrid study's
    P1: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-DistShift2-v0, env.test_seed=0]
    P2a: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N1-v0, env.test_seed=3]
    P2b: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N2-v0, env.test_seed=0]
    P2c: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N3-v0, env.test_seed=0]
    P3a: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N3-v0, env.test_seed=0]
    P3b: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS11N5-v0, env.test_seed=0]
  readings:
    paper: []
    once: [method.prediction.predicted_counts=once]
    retract: [method.prediction.retract=true]
    explore: [method.prediction.epsilon=0.05]
    latest: [learner.model_based.model=latest]
    retract_explore: [method.prediction.retract=true, method.prediction.epsilon=0.05]
    all: [method.prediction.predicted_counts=once, method.prediction.retract=true,
          method.prediction.epsilon=0.05, learner.model_based.model=latest]
    explore_both: [learner.model_based.epsilon=0.05]
    # prediction as a prior (method.prediction.prior=pseudo_counts, added after the first run): the
    # outcome distribution, not the shrunk mean, as pseudo-counts of total 0.1 that the first
    # real try outweighs, greedy as the paper's learner
    prior: [method.prediction.prior=pseudo_counts]
  claims:
    final: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
            text: "prediction ends with more cumulative reward than no transfer (no final-policy harm)"}
    final_gap: {better: prediction, than: no_transfer, metric: final_policy_gap, lower: true,
                text: "prediction's final greedy policy is closer to the optimal one than no transfer's"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer"}
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning below no transfer's (the paper's G1)"}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/mb_mechanism_minigrid; make experiments: results/experiments
