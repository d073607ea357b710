"""Environment families (domains) as they plug into the experiment protocol.

Every domain module has the same face, which experiment.py calls:
- ``validate(cfg)``: check the ``env`` config and its files; raise InputError naming the key;
- ``env_texts(cond)``: the contents of the files the run reads (maps, enclosures), hashed into
  the run id so an edited file never reuses stale results;
- ``train(cond, p, seed) -> (AgentKnowledge, info)``: the training task from fresh knowledge,
  and scalar facts about it for the run's summary (e.g. how often it was solved);
- ``test(cond, ak, p, seed) -> (rewards, counters, extra summary)``: the test task.
"""
from .. import algorithm as alg


def new_env_knowledge(cond, n_states, n_actions, learner):
    """Fresh environment-centric knowledge sized for a task, as the condition configures it."""
    return alg.new_env_knowledge(n_states, n_actions, cond["q_init"], learner,
                                 cond["max_successors"], cond["max_predecessors"])


def family(name: str):
    """The domain module of an environment family, or None."""
    from . import grid, network, robot
    return {"grid": grid, "robot": robot, "network": network}.get(name)


FAMILIES = ("grid", "robot", "network")
