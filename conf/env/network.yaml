# Transmission routing in a wireless mesh network, paper Section III-C. Values the paper gives
# are marked (paper); the rest are our choices, each with its reason.
family: network
domain: predtransfer.envs.network.domain   # the module that runs it (predtransfer/envs/__init__.py)
test_map: mesh64          # a name for the summary's env column (the network is all config)
network:
  nodes: 64               # (paper)
  degree: 5               # each node linked to 5 neighbours, Havel-Hakimi (paper)
  # networkx's Havel-Hakimi graph is deterministic and lattice-like (diameter 20: messages of
  # ~10 hops, destinations rarely a neighbour); a mesh has no such order, so we randomise it
  # with 10 x |E| degree- and connectivity-preserving double-edge swaps (diameter ~4).
  randomise: true
  seed: 2018              # the network (graph and link qualities): one fixed network, like a map
  # Link quality beta, log-uniform on [0.1, 10]: mean hop costs 1 / (1 + beta) from 0.09 to
  # 0.91, so the choice of link matters, spread evenly on a log scale around beta = 1.
  beta_low: 0.1
  beta_high: 10.0
  beta_bins: 50           # shared features and abstract policy see beta in 50 bins (paper), equal on the log scale so equally filled
  arrival_reward: 10.0    # +10 when the message reaches its destination (paper)
  max_hops: 100           # a message not delivered in 100 hops is dropped and a new one starts: paper silent; > 20x the typical route, so only loops hit it
  abstract_rebuild_every: 1000  # the abstract policy is rebuilt from the current Q this often: paper silent; as often as the predictor is retrained
  checkpoints: 50         # greedy policy evaluated exactly at 50 evenly spaced steps (the gap-to-optimal panel)
