"""The grid world (Section III-A): its maps and their parser (env.py), the domain glue
(domain.py), a seeded generator of map pairs (generate.py), the shipped maps (maps/)."""
