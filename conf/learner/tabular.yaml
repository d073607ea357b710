# Environment-centric learners L_e (Section III-A1, III-B1).
alpha: 0.2          # Q-learning rate, eq. 2 (paper)
gamma: 0.9          # discount, both learners (paper)
epsilon: 0.05       # Q-learning exploration (paper)
q_init: 10.0        # initial Q: the paper is silent; authors' code uses 10 (optimistic, which Section IV relies on)
random_ties: true   # greedy ties broken at random: paper silent; authors' code does so
model_based:
  epsilon: 0.0              # paper silent; authors' code acts greedily (optimism explores)
  max_backups: 200          # Section III-B1: up to 200 Q backups per real transition
  theta: 1.0e-5             # sweep stops below this priority: paper silent; "~0" in the authors' code
  priority_weight: probability  # predecessor priority |dV| * P(s'|s,a) (Moore & Atkeson); authors' code: count
  max_successors: 16        # capacity of the model per (s, a); a run stops with an error if exceeded
  max_predecessors: 64      # capacity of the predecessor list per state
