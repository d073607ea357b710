# @package _global_
# Written by `python -m predtransfer experiment=tuning` (results/experiments/tuning/TUNING.md): the paper variant, each
# (learner, method) under its values tuned on held-out generated maps with one budget per method;
# abstract policy's tau is one of them (so no tuning seeds). make experiments copies it to
# conf/variant/tuned.yaml; edit the study, not this file.
variant:
  name: tuned
method:
  abstract_policy:
    tuning_share: 0
per_method:
  q_learning:
    no_transfer:
    - learner.alpha=0.5
    - learner.epsilon=0.05
    - learner.q_init=0.0
    shared_features:
    - learner.alpha=0.5
    - learner.epsilon=0.05
    - learner.q_init=10.0
    - method.shared_features.alpha=0.5
    - method.shared_features.q_init=0.0
    abstract_policy:
    - learner.alpha=0.5
    - learner.epsilon=0.05
    - method.abstract_policy.q_init=0.0
    - method.abstract_policy.taus=[1000]
    prediction:
    - learner.alpha=0.5
    - learner.epsilon=0.1
    - learner.q_init=0.0
    prediction_scratch:
    - learner.alpha=0.5
    - learner.epsilon=0.05
    - learner.q_init=0.0
    compute_matched:
    - learner.alpha=0.5
    - learner.epsilon=0.05
    - learner.q_init=0.0
  model_based:
    no_transfer:
    - learner.model_based.epsilon=0.0
    - learner.q_init=0.0
    shared_features:
    - learner.model_based.epsilon=0.0
    - learner.q_init=10.0
    - method.shared_features.alpha=0.1
    - method.shared_features.q_init=0.0
    abstract_policy:
    - learner.model_based.epsilon=0.0
    - method.abstract_policy.q_init=0.0
    - method.abstract_policy.taus=[100]
    prediction:
    - learner.model_based.epsilon=0.05
    - learner.q_init=0.0
    prediction_scratch:
    - learner.model_based.epsilon=0.0
    - learner.q_init=0.0
    compute_matched:
    - learner.model_based.epsilon=0.0
    - learner.q_init=0.0
