# Environment-centric learners L_e (Section III-A1, III-B1).
alpha: 0.2          # Q-learning rate, eq. 2 (paper)
gamma: 0.9          # discount, both learners (paper)
epsilon: 0.05       # Q-learning exploration (paper)
q_init: 10.0        # initial Q: the paper is silent; authors' code uses 10 (optimistic, which Section IV relies on)
random_ties: true   # greedy ties broken at random: paper silent; authors' code does so
model_based:
  epsilon: 0.0              # paper silent; authors' code acts greedily (Form1.cs: OptimalPolicy)
  model: counts             # counts: eq. 4's T[s,a,s'] (paper) | latest: each transition replaces the pair's model (authors' code's "amnesia")
  max_backups: 200          # Section III-B1: up to 200 Q backups per real transition (paper; authors' code 120)
  # what max_backups counts: states, popped states each backing up every tried action (ours,
  # as the authors' maxUpdates counts loop iterations, ModelBasedValue.cs) | values, Q values
  # (the paper's "up to 200 Q values were updated according to (4)": eq. 4 sets one value)
  cap: states
  theta: 1.0e-5             # sweep stops at priorities <= theta: ours, an exception to the rule (README): the authors' double.Epsilon (ModelBasedValue.cs:224) with eq. 4's counts keeps the queue from emptying (measured 315 vs 3 backups per step, 72 s vs 0.7 s per run); 1e-5 is 1e-6 of the goal reward
  priority_weight: count    # predecessor priority |dV| * T[p,b,u]: paper silent; authors' code (ModelBasedValue.cs:246) | probability: |dV| * P(u|p,b) (Moore & Atkeson)
  max_successors: 16        # capacity of the model per (s, a); a run stops with an error if exceeded
  max_predecessors: 64      # capacity of the predecessor list per state
  # ours: the compute-matched control's budget, transfer by prediction's mean backups a step,
  # is measured on this many prediction runs on seeds of their own (root_seed + 2), before the
  # scored runs: 5 is the fewest seeds a verdict rests on (run.min_seeds)
  matched_pilot_seeds: 5
dyna_q:
  planning_steps: 0         # planning updates a real step; 0: |A|, transfer by prediction's budget with Q-learning (learners/dyna_q.py)
