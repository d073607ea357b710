# @package _global_
# Question: does the confident predicate (method.prediction.predicate=confident: a pair is
# trusted when a stated bound says its most frequent outcome is its true most likely one, and
# no longer once its checked predictions err too often; with method.prediction.knownness=kwik,
# after one consistent outcome, by an exact bound once contradicted), or prediction as a prior that real
# experience overrides (method.prediction.prior=pseudo_counts), make transfer by prediction
# safe: never worse than no transfer, while keeping most of what prediction gains?
# The targets were set before any run; every part under the three predicates and the prior,
# both learners where the figure has them, 20 seeds; each target checked for every reading.
study:
  question: >-
    Is transfer by prediction under the confident predicate, or with its predictions taken as
    a prior, never worse than no transfer, at
    every rate of prediction errors drawn at query time (Fig. 6) or of sensing errors in
    training, on the robot, and on generated grid worlds, while keeping most of the novel
    predicate's gain?
  kind: targets                      # a comparison of predicates part by part, with stated targets (predtransfer/studies/targets.py)
  overrides: []                      # the figures' own 20 seeds
  predicates: [novel, authors_code, confident]
  readings:                          # beside the predicates: the novel predicate's prediction as a prior, and the confident predicate with kwik known-ness
    prior: [method.prediction.prior=pseudo_counts]
    kwik: [method.prediction.predicate=confident, method.prediction.knownness=kwik]
  judged: [novel, authors_code, confident, prior, kwik]  # each target checked for each (but the one it is measured against)
  parts:
    query_errors: {figure: fig6, axis: "random answers at query time, Fig. 6"}
    sensing_errors: {figure: sensing, axis: "random consequences recorded in training"}
    robot: {figure: fig8, axis: "the robot's own errors",
            overrides: ["figure.methods=[no_transfer,prediction]", "figure.controls=[]"]}
  pairs_studies: [generated, minigrid]  # pairs studies (their own reports), read under their names for the readings
  pairs_readings:
    generated: {novel: q_gamma0, authors_code: authors_code, confident: confident, prior: prior, kwik: kwik}
    minigrid: {novel: front_ego, authors_code: authors_code, confident: confident, prior: prior, kwik: kwik}
  targets:
    T1:
      kind: not_worse
      text: "at every error rate up to 30%, both learners, the cost of learning is not worse than no transfer's (interval of the difference not below 0)"
      metric: cost_of_learning
      parts: [query_errors, sensing_errors]
    T2:
      kind: keeps
      text: "at 0% errors it keeps at least 80% of the novel predicate's reduction in cost of learning (means over seeds)"
      of: novel
      share: 0.8
      variant: p=0%
      metric: cost_of_learning
      parts: [query_errors, sensing_errors]
    T3:
      kind: at_least
      text: "robot: at least 85% of the used predictions right (mean over seeds)"
      metric: prediction_accuracy
      value: 0.85
      parts: [robot]
    T4:
      kind: not_worse
      text: "robot: the cost of learning no worse than the novel predicate's (interval of the difference not below 0)"
      than: novel
      metric: cost_of_learning
      parts: [robot]
    T5:
      kind: pairs_share
      text: "generated grid pairs: G1 (prediction's cost of learning below no transfer's) reproduced on at least 95% of pairs, both learners"
      study: generated
      claim: G1
      share: 0.95
    T6:
      kind: pairs_not_worse
      text: "generated grid and MiniGrid pairs: the final policy (its gap to the optimum) never worse than no transfer's on any pair (interval of the paired difference not below 0), both learners"
      studies: [generated, minigrid]
      claim: final_policy
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/confident; make experiments: results/experiments
