# @package _global_
# The paper's text, read as its prose intends (paper-gaps.md). The default.
variant:
  name: paper
