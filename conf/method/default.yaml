# Knowledge transfer methods (Section III). A figure picks some of them by name.
prediction:                 # Algorithm 1, transfer by prediction
  predicate: novel          # novel (Section II's example: <s,a> novel, <d,a> seen) | literal (eq. 3 as printed, and the sentence after it) | authors_code | confident
  delta: 0.05               # confident: the mode bound holds for all pairs at once with probability 1 - delta (predtransfer/core/predicates.py)
  validation_epsilon:       # confident: a pair whose checked predictions' error rate has a 95% Wilson lower bound above this is no longer trusted
    q_learning: 0.05        # our choice, before any run: from 5% wrong predictions on, Fig. 6's Q-learning costs more than no transfer
    model_based: 0.05       # our choice, the same
    dyna_q: 0.05            # as Q-learning's, whose updates it makes
    sarsa: 0.05             # ours, as Q-learning's: a learner of one value update a transition
    expected_sarsa: 0.05    # the same
    dyna_sarsa: 0.05        # as SARSA's, whose updates it makes
    dyna_expected_sarsa: 0.05  # as Expected SARSA's
  # confident: when a pair knows its mode. bound: the mode bound above (Hoeffding, union over
  # all pairs) | kwik: after n_known consistent outcomes; a contradiction (another outcome)
  # makes it unknown, and it then knows by an exact per-pair bound (Clopper-Pearson at
  # 1 - delta), and a wrong check distrusts it unless its right checks show a majority by the
  # same test (validation_epsilon unread) (predtransfer/core/predicates.py)
  knownness: bound
  n_known: 1                # ours: in a deterministic world one outcome is the whole truth
  t_a: 1                    # eq. 3 threshold on T_a[d,a] (paper)
  t_e:                      # eq. 3 threshold on T_e[s,a] (paper, per learner)
    q_learning: 1000
    model_based: 1
    dyna_q: 1000            # as Q-learning's (a Dyna-Q agent with prediction is not the paper's)
    sarsa: 1000             # ours, as Q-learning's: it, too, learns a pair's value over many real tries
    expected_sarsa: 1000    # the same
    dyna_sarsa: 1000        # as SARSA's
    dyna_expected_sarsa: 1000  # as Expected SARSA's
  predictor: q_gamma0       # q_gamma0: gamma = 0 Q-learners (paper) | sample_mean (authors' code)
  predictor_alpha: 0.2      # paper
  # How the authors_code predicate counts (the novel predicate counts neither): ours
  # (kept so that the readings study's authors_code reading stays what it was measured as) or
  # as their code counts (the authors_code variant): from the agent's creation, since their
  # step counter is never reset between tasks, and on arrival (LinearEgoAlloValue.cs:166, 202-207)
  steps_counted: task       # task | agent: the 10 steps without transfer, from each task's start or the agent's creation
  visits_counted: departures  # departures | arrivals: on arrival, the start's initial placement is no visit
  rounding: change          # change: s + round(change) (ours) | position: round(s + change) (LinearEgoAlloValue.cs:212)
  # model-based: how predicted transitions stay in the counts model. every_visit (paper,
  # authors' code: each visit before the first real try adds one, so k visits leave k
  # predicted counts beside the first real one) | once (one per (s, a): each replaces the last)
  predicted_counts: every_visit
  retract: false            # model-based: a real try of (s, a) takes its predicted counts out of the model (true: real experience alone stays)
  # Prediction as a prior that real experience overrides. none: a prediction is one transition
  # (paper). pseudo_counts (novel predicate only): it stands for an untried (s, a) alone (t_e is
  # 1 for every learner: the first real try ends it) and is re-set, not added, at each visit;
  # the tabular predictor gives the pair's whole outcome distribution (its outcome counts;
  # another predictor, its prediction as one outcome). Model-based: the distribution enters the
  # model as pseudo-counts of total kappa; Q-learning: one update with the most frequent
  # outcome's state and the median of the pair's last 15 rewards (mis-sensed ones cannot move it).
  prior: none
  # ours, before any run: below 1, so one real transition outweighs the whole prior (it keeps
  # 1 / (1 + kappa) = 91% of the weight); before any real try the strength does not matter
  # (eq. 4 normalises), so kappa sets only how fast real experience overrides the prior
  kappa: 0.1
  predicted_update: sweep   # model-based: a predicted transition gets the update a real one gets, a prioritized sweep (paper: "as if the predicted transition had actually happened"; authors' code the same) | backup: Q[s,a] alone
  epsilon: null             # the prediction agent's exploration: null = the learner's (paper: one epsilon); authors' code: 0, greedy
  mlp:                      # predictor: mlp, the network domain's L_a (Section III-C)
    hidden: 10              # one hidden layer of 10 units (paper)
    history: 10000          # trained on the 10,000 most recent transitions (paper)
    retrain_every: 1000     # retrained every 1000 steps (paper)
    epochs: 2               # passes over the history per retraining: paper silent; each retraining continues from the current weights (as MATLAB's train does), so a few passes suffice
    rate: 0.01              # SGD step size: paper silent (MATLAB used Levenberg-Marquardt); small enough for rewards of size 10
shared_features:            # Konidaris et al. 2012
  alpha: 0.1                # agent-centric Q-learner (paper; authors' code 0.9)
  gamma: 0.9                # paper
  visits: 1                 # Q_env[s,:] = Q_agent[d,:] on the first visits of s: "novel states" (paper); code: first t_e
  # when: departure, as the agent acts in s, after the update into s read its initial Q (the
  # authors' code: LinearEgoAlloValue.cs update() sets Qtable[newState] after
  # alloLearner.update into it) | arrival, as the agent arrives in s, before that update (the
  # paper's "Q-values for novel ... states are initialized": set before they are read)
  initialise: departure
  q_init: ${learner.q_init} # agent-centric Q start: paper silent, same optimism as L_e
abstract_policy:            # Freire & Costa 2015
  taus: [100, 1000, 10000, 100000]  # paper; figures show the best (highest mean final reward) on the tuning seeds
  # ours: the paper chose tau by the runs it scored, which favours abstract policy by the best
  # of four noisy means; each tau again on seeds of its own, as many as this share of
  # run.seeds (rounded up: 10 of 20), half again abstract policy's runs (0: the paper's way)
  tuning_share: 0.5
  q_init: 0.0               # the learner's Q start under this method: paper silent; authors' code 0 (FreireValue.cs:34)
noisy_prediction:           # Section III-A3: a perfect predictor with simulated errors (Fig. 6)
  error_rates: [0.0, 0.01, 0.05, 0.1, 0.2, 0.3]
  offsets: [-1, 1]          # random s' from the box of offsets -1..1 per state variable, 3x3 around the agent (paper); authors' code: [-1, 0]
  reward_low: -1.0          # random r ~ U(-1, 0) (paper)
  reward_high: 0.0
sensing_prediction:         # transfer by prediction whose agent-centric sensing errs in training (a noise model the counts can see): with probability p a recorded consequence is a random one, drawn as noisy_prediction's errors are
  error_rates: [0.0, 0.05, 0.1, 0.2, 0.3]  # up to 30%, as Fig. 6's sweep
