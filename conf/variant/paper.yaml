# @package _global_
# The paper's text, read as its prose intends. The default.
variant:
  name: paper
