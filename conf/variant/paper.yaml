# @package _global_
# The paper, by one rule (README, "Two variants"): the paper's text where it speaks; the authors'
# code where the paper is silent; a choice of our own only where both are silent. The values
# live in conf/env, conf/learner and conf/method, each marked (paper), authors' code, or ours.
variant:
  name: paper
