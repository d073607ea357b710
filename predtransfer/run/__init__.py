"""From a config to stored runs: the schema and its check (config.py), a figure's conditions
and run ids (conditions.py), one run and a figure's runs over the cores (runner.py), the
results on disk (store.py)."""
