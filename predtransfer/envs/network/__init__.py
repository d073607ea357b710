"""Network routing (Section III-C): the mesh and its tables (env.py), the domain glue and its
run loop (domain.py)."""
