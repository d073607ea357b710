# @package _global_
# Question: does transfer by prediction carry over to MiniGrid, a benchmark nobody here drew,
# and how much of its gain is transfer rather than a predictor learned within the test task?
# Layouts are compiled from the real environments (predtransfer/envs/minigrid/env.py). Any pair:
# python -m predtransfer experiment=minigrid env.train_id=ID env.train_seed=0 env.test_id=ID env.test_seed=0 run.results_dir=DIR
defaults:
  - override /env: minigrid   # so that a pair's env.train_id=... on the command line is a key
study:
  question: >-
    Does transfer by prediction lower the cost of learning on MiniGrid layouts, and is its gain
    transfer (against the same predictor learned from scratch in the test task)?
  kind: pairs
  figure: transfer
  overrides:
    - env=minigrid
    - run.seeds=20
    # the layouts have 35-80 open cells (the grid maps ~500): 100,000 steps is some 400
    # DistShift episodes of max_steps 252, set before any run
    - run.train_steps=100000
    - run.steps=100000
    - figure.methods=[no_transfer,shared_features,abstract_policy,prediction,prediction_scratch]
  pairs:   # P1-P3: a Gymnasium id and the reset seed that fixes its layout
    P1: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-DistShift2-v0, env.test_seed=0]
    P2a: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N1-v0, env.test_seed=3]
    P2b: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N2-v0, env.test_seed=0]
    P2c: [env.train_id=MiniGrid-LavaCrossingS9N1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N3-v0, env.test_seed=0]
    P3a: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS9N3-v0, env.test_seed=0]
    P3b: [env.train_id=MiniGrid-DistShift1-v0, env.train_seed=0, env.test_id=MiniGrid-LavaCrossingS11N5-v0, env.test_seed=0]
  readings:
    front_ego: []                                    # the default: the cell ahead, moves in the agent's frame
    compass_map: [env.reading=front_compass, env.frame=map]  # the paper's reading: heading known, map-frame moves
    native: [env.rewards_kind=native]                # MiniGrid's own rewards (all >= 0: the cost of learning is 0 by construction)
    authors_code: [method.prediction.predicate=authors_code]  # the authors' code's predicate, under the default reading: the confident study's T6 for it
    confident: [method.prediction.predicate=confident]  # the confident predicate, under the default reading (its study: experiments/confident.yaml)
    prior: [method.prediction.prior=pseudo_counts]       # the prediction as a prior that real experience overrides (experiments/confident.yaml)
    kwik: [method.prediction.predicate=confident, method.prediction.knownness=kwik]  # the confident predicate with KWIK-style known-ness (experiments/confident.yaml)
  claims:
    # (under native every reward is >= 0, so the cost of learning is 0 in every run: skipped)
    beats_none: {better: prediction, than: no_transfer, metric: cost_of_learning, skip_readings: [native],
                 text: "prediction lowers the cost of learning below no transfer's"}
    beats_scratch: {better: prediction, than: prediction_scratch, metric: cost_of_learning, skip_readings: [native], share_over: no_transfer,
                    text: "the trained predictor lowers it below the same predictor learned in the test task alone"}
    final_none: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
                 text: "prediction ends with more cumulative reward than no transfer"}
    # against the optimum (envs.yardstick_facts), lower is better; where both methods end
    # optimal (a gap of 0 in every run) final_policy has no evidence either way (and is then
    # no worse: what the confident study's T6 reads from it)
    final_policy: {better: prediction, than: no_transfer, metric: final_policy_gap, lower: true,
                   text: "prediction ends with a final policy closer to the optimum than no transfer's (where it is not reproduced, the confident study's T6 asks it be no worse)"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer (the optimum's reading of converging sooner)"}
  curves: true
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/minigrid; make experiments: results/experiments
