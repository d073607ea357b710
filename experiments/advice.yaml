# @package _global_
# Question: does the README's advice on which prediction to use hold on maps that chose
# nothing? The advice is fixed before these runs, from the confident study's error sweeps and
# the generated study's 20 pairs: per learner, the reading of the predicate with the most
# generated pairs better than no transfer on cost of learning, final reward and convergence
# (epsilon-optimal sooner) together, and worse on none (model-based: kwik; Q-learning: the
# prior), beside the paper's novel predicate. It holds when no held-out pair shows it worse
# than no transfer on any of the three. 10 new pairs (seeds 5000-5009: the generated study
# uses 1000-1019, the tuning study 3000-3003), the generator's parameters as the generated
# study's, 10 seeds, the paper's protocol; no controls (the advice is against no transfer).
study:
  question: >-
    Does the advice on which prediction to use (model-based: the confident predicate with
    KWIK-style known-ness; Q-learning: the prior) hold on held-out generated maps on cost of
    learning, final reward and convergence together?
  kind: pairs
  figure: transfer
  overrides:
    - run.seeds=10
    - figure.methods=[no_transfer,prediction]
    - figure.controls=[]
  generate: {pairs: 10, seed: 5000, width: 30, height: 12, wall_density: 0.15, lava_pools: 4,
             pool_size: 5, lava_free: false}
  readings:
    novel: []                                            # the paper's predicate
    prior: [method.prediction.prior=pseudo_counts]        # the advice for Q-learning
    kwik: [method.prediction.predicate=confident, method.prediction.knownness=kwik]  # the advice for the model-based learner
  claims:
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning below no transfer's"}
    final: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
            text: "prediction ends with more cumulative reward than no transfer"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer"}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/advice; make experiments: results/experiments
