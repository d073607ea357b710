"""Judging and showing stored results only: the statistics behind every interval and verdict
(statistics.py), condition names (labels.py), the paper's claims (claims.py), tables
(tables.py) and figures (figures.py)."""
