# @package _global_
# Question: does transfer by prediction carry over to Gymnasium's FrozenLake, firm and
# slippery, and where the ice is slippery, does the paper's one-sample predictor (a mean
# change per agent-centric pair) break, and does predicting the outcome distribution (the
# prediction as a prior, method.prediction.prior=pseudo_counts) repair it?
# Tasks are compiled from Gymnasium itself (predtransfer/envs/gym_tabular/env.py), the maps
# drawn by Gymnasium's own generate_random_map: training maps seeds 1-3, test maps seeds
# 101-103 (so no test map is a training map), 8x8 and 12x12, both tasks of a pair on the same
# ice. All of this, the steps and the seeds were set before any run. Any pair:
# python -m predtransfer experiment=frozen_lake env.train.map_seed=1 env.test.map_seed=101 run.results_dir=DIR
defaults:
  - override /env: gym_tabular   # so that a pair's env.train.map_seed=... on the command line is a key
study:
  question: >-
    Does transfer by prediction lower the cost of learning on FrozenLake maps of Gymnasium's
    own generator, firm and slippery, is its gain transfer (against the predictor learned in
    the test task alone) and not computation, and on slippery ice does predicting the outcome
    distribution do better than the paper's one-sample prediction?
  kind: pairs
  figure: transfer
  overrides:
    - env=gym_tabular
    - run.seeds=10
    # 64 or 144 states (the grid maps ~500), episodes of at most 100 steps (FrozenLake-v1's
    # own time limit): 100,000 steps is at least 1,000 episodes in each task. (Set from the
    # cost alone: the model-based learner sweeps some 12-15 states a step on slippery ice,
    # so 200,000 would double the study's 10 minutes; no verdict had been read.)
    - run.train_steps=100000
    - run.steps=100000
    - figure.methods=[no_transfer,prediction]
    - figure.controls=[prediction_scratch,compute_matched]
  pairs:   # F: firm ice, S: slippery (Gymnasium's: 1/3 intended, 1/3 to each side); 8 or 12: the map's size
    F8a: [env.train.map_size=8, env.train.map_seed=1, env.test.map_size=8, env.test.map_seed=101]
    F8b: [env.train.map_size=8, env.train.map_seed=2, env.test.map_size=8, env.test.map_seed=102]
    F8c: [env.train.map_size=8, env.train.map_seed=3, env.test.map_size=8, env.test.map_seed=103]
    F12a: [env.train.map_size=12, env.train.map_seed=1, env.test.map_size=12, env.test.map_seed=101]
    F12b: [env.train.map_size=12, env.train.map_seed=2, env.test.map_size=12, env.test.map_seed=102]
    F12c: [env.train.map_size=12, env.train.map_seed=3, env.test.map_size=12, env.test.map_seed=103]
    S8a: [env.train.map_size=8, env.train.map_seed=1, env.test.map_size=8, env.test.map_seed=101, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
    S8b: [env.train.map_size=8, env.train.map_seed=2, env.test.map_size=8, env.test.map_seed=102, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
    S8c: [env.train.map_size=8, env.train.map_seed=3, env.test.map_size=8, env.test.map_seed=103, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
    S12a: [env.train.map_size=12, env.train.map_seed=1, env.test.map_size=12, env.test.map_seed=101, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
    S12b: [env.train.map_size=12, env.train.map_seed=2, env.test.map_size=12, env.test.map_seed=102, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
    S12c: [env.train.map_size=12, env.train.map_seed=3, env.test.map_size=12, env.test.map_seed=103, env.train.kwargs.is_slippery=true, env.test.kwargs.is_slippery=true]
  readings:
    novel: []                                            # the paper's predictor and predicate
    prior: [method.prediction.prior=pseudo_counts]        # the pair's outcome distribution, as a prior real experience overrides
    confident: [method.prediction.predicate=confident]    # predicts only a pair whose likeliest outcome is known to be more likely than not (on slippery ice: none)
  claims:
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning (against a random walk: conf/env/gym_tabular.yaml) below no transfer's"}
    final: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
            text: "prediction ends with more cumulative reward than no transfer"}
    beats_scratch: {better: prediction, than: prediction_scratch, metric: cost_of_learning, share_over: no_transfer,
                    text: "the trained predictor lowers it below the same predictor learned in the test task alone (the gain is transfer)"}
    beats_matched: {better: prediction, than: compute_matched, metric: cost_of_learning,
                    text: "prediction lowers it below no transfer given prediction's work a step (the gain is not the computation)"}
    final_policy: {better: prediction, than: no_transfer, metric: final_policy_gap, lower: true,
                   text: "prediction ends with a final policy closer to the optimum than no transfer's"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer"}
  curves: true
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/frozen_lake; make experiments: results/experiments
