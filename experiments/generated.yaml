# @package _global_
# Question: does transfer by prediction lower the cost of learning on grid worlds nobody chose?
# 20 train/test pairs drawn by the seeded generator (predtransfer/envs/grid/generate.py: the
# generator's defaults, 30 x 12 cells, set before any run), the paper's protocol (400,000
# steps each), both learners, the four methods and prediction's two controls (the predictor
# learned in the test task alone; no transfer on prediction's compute), under each reading.
study:
  question: >-
    Does transfer by prediction lower the cost of learning (G1) on generated grid worlds, and
    where it does not, what in the map makes the prediction wrong?
  kind: pairs
  figure: transfer
  overrides:
    - run.seeds=10
    - figure.controls=[prediction_scratch,compute_matched]
  generate: {pairs: 20, seed: 1000, width: 30, height: 12, wall_density: 0.15, lava_pools: 4,
             pool_size: 5, lava_free: false}
  readings:
    q_gamma0: []                                       # the paper's predictor (gamma = 0 Q-learners)
    sample_mean: [method.prediction.predictor=sample_mean]  # the authors' code's per-pair means
    authors_code: [method.prediction.predicate=authors_code]  # the authors' code's predicate (their first t_e visits): the confident study's T5 and T6 for it
    confident: [method.prediction.predicate=confident]  # the confident predicate (its study: experiments/confident.yaml)
    prior: [method.prediction.prior=pseudo_counts]       # the prediction as a prior that real experience overrides (experiments/confident.yaml)
    kwik: [method.prediction.predicate=confident, method.prediction.knownness=kwik]  # the confident predicate with KWIK-style known-ness (experiments/confident.yaml)
  claims:
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning below no transfer's (the paper's G1)"}
    final: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
            text: "prediction ends with more cumulative reward than no transfer (not a worse final policy)"}
    beats_scratch: {better: prediction, than: prediction_scratch, metric: cost_of_learning, share_over: no_transfer,
                    text: "the trained predictor lowers it below the same predictor learned in the test task alone (the gain is transfer)"}
    beats_matched: {better: prediction, than: compute_matched, metric: cost_of_learning,
                    text: "prediction lowers it below no transfer given prediction's work a step (the gain is not the computation)"}
    # against the optimum (envs.yardstick_facts), lower is better; where both methods end
    # optimal (a gap of 0 in every run) final_policy has no evidence either way (and is then
    # no worse: what the confident study's T6 reads from it)
    final_policy: {better: prediction, than: no_transfer, metric: final_policy_gap, lower: true,
                   text: "prediction ends with a final policy closer to the optimum than no transfer's (where it is not reproduced, the confident study's T6 asks it be no worse)"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer (the optimum's reading of converging sooner)"}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/generated; make experiments: results/experiments
