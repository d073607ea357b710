"""Any Gymnasium task with Discrete spaces and an enumerable model, compiled into tables
(env.py), with an agent-centric reading of its state (readings.py); its domain module is
domain.py."""
