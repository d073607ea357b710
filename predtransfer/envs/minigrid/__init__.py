"""MiniGrid layouts compiled into tables (env.py), and the domain glue (domain.py)."""
