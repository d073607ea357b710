# @package _global_
# Question: do the paper's grid-world verdicts (Figs. 3-5) hold when every method runs under
# its own best values, found with the same budget per method on maps the claims never see?
# Designed before any run: 4 held-out train/test pairs drawn by the generator (seeds 3000-3003,
# the generated study's map parameters; the generated study uses 1000-1019), 5 seeds a trial,
# the paper's protocol (400,000 + 400,000 steps). The grids: the issue's values for Q-learning
# (alpha 0.1 / 0.2 / 0.5, epsilon 0.05 / 0.1, initial Q 0 / 10); the model-based learner has
# no alpha (eq. 4's model), so its exploration and initial Q. The picks become the tuned
# variant (conf/variant/tuned.yaml), whose Figs. 3-5 make figures runs and CLAIMS.md judges.
# python -m predtransfer experiment=tuning
study:
  kind: tuning
  question: >-
    Which verdicts of Figs. 3-5 move when every method, not only abstract policy, runs under
    its own values tuned with the same budget on held-out generated maps?
  figure: transfer
  overrides:
    - run.seeds=5
    - method.abstract_policy.tuning_share=0   # its tau is one of the tuned values
  generate: {pairs: 4, seed: 3000, width: 30, height: 12, wall_density: 0.15, lava_pools: 4,
             pool_size: 5, lava_free: false}
  methods: [no_transfer, shared_features, abstract_policy, prediction, prediction_scratch,
            compute_matched]
  objective: cost_of_learning   # the claims' first metric, in its units (higher is better)
  # The same trials for every method of a learner: the full grid of the learner's keys (12 and
  # 6 points), so a method with keys of its own gets a draw of its larger grid, not more trials.
  budget: {q_learning: 12, model_based: 6}
  sampler_seed: 45
  space:
    q_learning: {learner.alpha: [0.1, 0.2, 0.5], learner.epsilon: [0.05, 0.1],
                 learner.q_init: [0.0, 10.0]}
    model_based: {learner.model_based.epsilon: [0.0, 0.05, 0.1], learner.q_init: [0.0, 10.0]}
  method_space:
    # abstract policy's own initial Q replaces the learner's (method.abstract_policy.q_init)
    abstract_policy: {learner.q_init: null, method.abstract_policy.q_init: [0.0, 10.0],
                      method.abstract_policy.taus: [[100], [1000], [10000], [100000]]}
    # the agent-centric learner's rate and initial values (Konidaris et al.'s shared features)
    shared_features: {method.shared_features.alpha: [0.1, 0.5, 0.9],
                      method.shared_features.q_init: [0.0, 10.0]}
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/tuning; make experiments: results/experiments
