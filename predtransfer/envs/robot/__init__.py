"""The simulated robot (Section III-B): a pymunk model of the iRobot Create (env.py), the
domain glue (domain.py), the shipped enclosures (enclosures/)."""
