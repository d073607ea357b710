# @package _global_
# Question: does the confident predicate (method.prediction.predicate=confident: a pair is
# trusted when a stated bound says its most frequent outcome is its true most likely one, and
# no longer once its checked predictions err too often) make transfer by prediction safe:
# never worse than no transfer, while keeping most of what prediction gains?
# The targets were set before any run; every part under the three predicates,
# both learners where the figure has them, 20 seeds.
study:
  question: >-
    Is transfer by prediction under the confident predicate never worse than no transfer, at
    every rate of prediction errors drawn at query time (Fig. 6) or of sensing errors in
    training, on the robot, and on generated grid worlds, while keeping most of the novel
    predicate's gain?
  kind: targets                      # a comparison of predicates part by part, with stated targets (predtransfer/studies/targets.py)
  overrides: []                      # the figures' own 20 seeds
  predicates: [novel, authors_code, confident]
  parts:
    query_errors: {figure: fig6, axis: "random answers at query time, Fig. 6"}
    sensing_errors: {figure: sensing, axis: "random consequences recorded in training"}
    robot: {figure: fig8, axis: "the robot's own errors",
            overrides: ["figure.methods=[no_transfer,prediction]", "figure.controls=[]"]}
  pairs_studies: [generated, minigrid]  # pairs studies (their own reports) with a confident reading
  targets:
    T1:
      kind: not_worse
      text: "at every error rate up to 30%, both learners, the confident predicate's cost of learning is not worse than no transfer's (interval of the difference not below 0)"
      predicate: confident
      metric: cost_of_learning
      parts: [query_errors, sensing_errors]
    T2:
      kind: keeps
      text: "at 0% errors the confident predicate keeps at least 80% of the novel predicate's reduction in cost of learning (means over seeds)"
      predicate: confident
      of: novel
      share: 0.8
      variant: p=0%
      metric: cost_of_learning
      parts: [query_errors, sensing_errors]
    T3:
      kind: at_least
      text: "robot: at least 85% of the used predictions right (mean over seeds)"
      predicate: confident
      metric: prediction_accuracy
      value: 0.85
      parts: [robot]
    T4:
      kind: not_worse
      text: "robot: the confident predicate's cost of learning no worse than the novel predicate's (interval of the difference not below 0)"
      predicate: confident
      than: novel
      metric: cost_of_learning
      parts: [robot]
    T5:
      kind: pairs_share
      text: "generated grid pairs: G1 (prediction's cost of learning below no transfer's) reproduced on at least 95% of pairs, both learners"
      study: generated
      reading: confident
      claim: G1
      share: 0.95
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/confident; make experiments: results/experiments
