"""Algorithm 1 and its parts: algorithm.py (the loop, written once: choose and learn), the
knowledge transfer predicate's readings (predicates.py), the comparison methods (methods.py),
how a curve is read (metrics.py: cost of learning, convergence) and a run's random streams
(seeding.py)."""
