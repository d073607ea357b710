# @package _global_
# Question: why does transfer by prediction leave the model-based learner with a worse final
# policy than no transfer (GENERATED.md: 15 of 20 worlds with the paper's predictor), and
# which single change removes the harm?
# A wrong prediction (the paper's predictor shrinks a pair seen 2-3 times in training toward
# "no move") enters the counts model once per visit of s before the first real try of (s, a)
# (t_e = 1), so k visits leave k phantom counts against the one real one; and a greedy learner
# (epsilon 0) may never try an action its phantom makes look bad. Each reading changes one of
# those, or several together; everything else is the generated study's protocol (its 20
# worlds, seeds 1000-1019, and the paper's three test maps), set before any run.
study:
  question: >-
    Which change to how predicted transitions enter the model-based learner's model removes
    the final-policy harm of transfer by prediction, and so names its mechanism?
  kind: pairs
  figure: transfer
  overrides:
    - run.seeds=10
    - figure.methods=[no_transfer,prediction]
    - figure.learners=[model_based]
    - figure.controls=[]
  pairs:   # the paper's maps
    test1: [env.train_map=train, env.test_map=test1]
    test2: [env.train_map=train, env.test_map=test2]
    test3: [env.train_map=train, env.test_map=test3]
  generate: {pairs: 20, seed: 1000, width: 30, height: 12, wall_density: 0.15, lava_pools: 4,
             pool_size: 5, lava_free: false}   # the generated study's worlds
  readings:
    paper: []                                            # k predicted counts per k visits, kept for good
    once: [method.prediction.predicted_counts=once]      # one predicted count per (s, a)
    retract: [method.prediction.retract=true]            # the predicted counts out at the first real try
    explore: [method.prediction.epsilon=0.05]            # epsilon 0.05: every action gets tried
    latest: [learner.model_based.model=latest]           # the tracking model: the last transition alone (no transfer's too)
    retract_explore: [method.prediction.retract=true, method.prediction.epsilon=0.05]
    all: [method.prediction.predicted_counts=once, method.prediction.retract=true,
          method.prediction.epsilon=0.05, learner.model_based.model=latest]
    # a control added after the first run: both methods explore, so that exploration's own
    # effect on the final policy is not read as the removal of prediction's harm
    explore_both: [learner.model_based.epsilon=0.05]
    # prediction as a prior (method.prediction.prior=pseudo_counts, added after the first run): the
    # outcome distribution, not the shrunk mean, as pseudo-counts of total 0.1 that the first
    # real try outweighs, greedy as the paper's learner
    prior: [method.prediction.prior=pseudo_counts]
  claims:
    final: {better: prediction, than: no_transfer, metric: final_cumulative_reward,
            text: "prediction ends with more cumulative reward than no transfer (no final-policy harm)"}
    # the final policy against the optimum (envs.yardstick_facts; lower is better), the harm
    # itself: the final cumulative reward above also pays for each reading's exploration
    final_gap: {better: prediction, than: no_transfer, metric: final_policy_gap, lower: true,
                text: "prediction's final greedy policy is closer to the optimal one than no transfer's"}
    optimal_sooner: {better: prediction, than: no_transfer, metric: epsilon_optimal_step, lower: true,
                     text: "prediction reaches an epsilon-optimal policy sooner than no transfer"}
    G1: {better: prediction, than: no_transfer, metric: cost_of_learning,
         text: "prediction lowers the cost of learning below no transfer's (the paper's G1)"}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/mb_mechanism; make experiments: results/experiments
