"""The grid worlds as Gymnasium environments (envs/gym.py): Gymnasium's own checker, and bad
maps."""
import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

import predtransfer.envs.gym  # noqa: F401 (registers the ids)
from predtransfer.envs.grid import env as grid
from predtransfer.errors import InputError


@pytest.mark.parametrize("goal", grid.GOAL_TRANSITIONS)
def test_gymnasium_checker_passes(goal):
    check_env(gymnasium.make("predtransfer/GridWorld-test1-v0", goal=goal).unwrapped,
              skip_render_check=True)


def test_a_bad_map_stops_with_its_problem(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("#####\n#S.x#\n#####\n")
    with pytest.raises(InputError, match="unknown character 'x'"):
        gymnasium.make("predtransfer/GridWorld-v0", map=str(path))
