"""The random streams of a run, spawned from the root seed (no other module's imports: the
domains and the experiment protocol both use it)."""
import numpy as np


def phase_seeds(root_seed: int, seed: int) -> tuple:
    """Kernel seeds of the training and test tasks of run ``seed``, spawned from the root.

    Seed index i gets the same streams in every condition (common random numbers), so methods
    can be compared seed by seed.
    """
    child = np.random.SeedSequence(root_seed, spawn_key=(seed,))
    train, test = child.spawn(2)
    return int(train.generate_state(1)[0]), int(test.generate_state(1)[0])
