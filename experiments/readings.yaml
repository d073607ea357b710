# @package _global_
# Question: which of the paper's grid-world claims hold under every reading of the choices the
# paper leaves open, and which hang on one of them? From the paper variant, one choice changed
# at a time; the verdict of every grid claim (G1-G3 per test map and learner, Figs. 3-5; E1-E3
# per learner, Fig. 6) under each. python -m predtransfer experiment=readings
study:
  kind: readings
  question: >-
    Which of the paper's grid-world claims (G1-G3, E1-E3) hold under every reading of the
    choices the paper leaves open, and which hang on one of them?
  figures: [fig3, fig4, fig5, fig6]
  # half the figures' 20, for time (13 readings x 4 figures); the paper reading's runs are
  # make figures' seeds 0-9 (copied, not run again, when make figures has stored them)
  # The paper's claims alone: prediction's controls (Figs. 3-5's figure.controls) are left out
  overrides: [run.seeds=10, "figure.controls=[]"]
  readings:                   # each: the choice changed from the paper variant (conf/, README "Two variants")
    paper: []
    q_init_0: [learner.q_init=0]                        # paper silent; authors' code 10
    model_latest: [learner.model_based.model=latest]    # the authors' tracking model (paper: counts)
    predicted_backup: [method.prediction.predicted_update=backup]  # one backup, not a sweep
    predictor_sample_mean: [method.prediction.predictor=sample_mean]  # the authors' predictor
    predicate_authors_code: [method.prediction.predicate=authors_code]
    predicate_literal: [method.prediction.predicate=literal]  # eq. 3 as printed
    t_a_0: [method.prediction.t_a=0]                    # trust a pair after one experience (paper: 1)
    t_a_5: [method.prediction.t_a=5]                    # the robot's value
    goal_absorbing: [env.goal=absorbing]                # the goal as a terminal cell (paper: back to the start)
    weight_probability: [learner.model_based.priority_weight=probability]  # Moore & Atkeson (authors' code: count)
    shared_features_on_arrival: [method.shared_features.initialise=arrival]  # a novel state's agent-centric values set before the update into it reads them (ours, authors' code: after)
    cap_q_values: [learner.model_based.cap=values]      # "up to 200 Q values" counted in values, not popped states
run:
  results_dir: work/experiments   # the study's folder is <results_dir>/readings; make experiments: results/experiments
