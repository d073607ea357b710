# @package _global_
# Where the authors' published code differs from the paper's text.
# python -m predtransfer figure=fig3 variant=authors_code
variant:
  name: authors_code
method:
  prediction:
    predicate: authors_code
    predictor: sample_mean
  shared_features:
    alpha: 0.9
    visits: 1000
  abstract_policy:
    q_init: 0.0
learner:
  model_based:
    priority_weight: count
