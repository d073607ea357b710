# @package _global_
# The authors' published code (github.com/echalmers/MultiLevelRL, commit fc58331) throughout,
# where it differs from the paper variant; each value with the file it comes from. Their code
# covers the grid world only: for the robot and the network this changes the learners alone.
# python -m predtransfer figure=fig3 variant=authors_code
variant:
  name: authors_code
learner:
  alpha: 0.5                  # ModelFreeValue.cs:11 (the paper: 0.2)
  epsilon: 0.1                # Policy.cs EGreedyPolicy: greedy with probability defaultE = 0.9 (the paper: 0.05)
  model_based:
    model: latest             # LinearEgoAlloValue.cs:41 new ModelBasedValue(..., null, true): amnesia (ModelBasedValue.cs:62, 174-185)
    max_backups: 120          # ModelBasedValue.cs:14 maxUpdates (the paper: 200)
    theta: 5.0e-324           # ModelBasedValue.cs:224: the sweep stops when the top priority is <= double.Epsilon
method:
  prediction:
    predicate: authors_code   # LinearEgoAlloValue.cs:200-207, 224 (methods.py)
    predictor: sample_mean    # LinearEgoAlloValue.cs:60-67, 186-188: gamma = 0 models whose value is the mean
    # t_e stays the paper's per learner: their GUI's 1000 (Form1.cs:356-359) is that of the only
    # prediction agent it builds, a Q-learning one (LinearEgoAlloValue.cs:38-44 with `false`);
    # their code sets none for a model-based one, so the paper's 1 stands (results/reference/README.md)
    steps_counted: agent      # LinearEgoAlloValue.cs:11, 166, 207: `steps` is set once, at the agent's creation; ResetAllocentric (76-90) keeps it
    visits_counted: arrivals  # LinearEgoAlloValue.cs:202-207: the count of s grows when the agent arrives in s, then the test visits <= t_e
    rounding: position        # LinearEgoAlloValue.cs:212: Math.Round(d0 + alloNewState[0])
    epsilon: 0.0              # Form1.cs:359 "EgoAllo(fullPrediction)": OptimalPolicy, greedy
  shared_features:
    alpha: 0.9                # LinearEgoAlloValue.cs:57
    visits: 1000              # Form1.cs:356 updateTerminationStepCount = 1000 (counted on arrival: the first 1000 visits)
  noisy_prediction:           # LinearEgoAlloValue.cs:102-106 (handCodedPrediction)
    offsets: [-1, 0]          # rnd.Next(-1, 1) is -1 or 0
    reward_low: -0.1          # rnd.NextDouble() * 0.1 - 0.1
