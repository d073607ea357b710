"""The figures' own rules: the zoom panel, coinciding curves, titles."""
import pandas as pd

from predtransfer.analysis.figures import _zoom_end, coinciding_labels, figure_title


# ------------------------------------------------------------------------------ figures
def test_the_zoom_panel_reaches_past_every_minimum():
    T = 400_000
    early = pd.Series([0.0, -5.0, -1.0], index=[0, 100, 200])        # minimum at step 100
    late = pd.Series([0.0, -3.0, -9.0, -2.0], index=[0, 1000, 300_000, 400_000])
    assert _zoom_end([early, late], T) == (375_000, 0)   # a quarter past the later minimum
    assert _zoom_end([early], T) == (4_000, 0)           # at least 1% of the run
    never = pd.Series([0.0, -1.0, -2.0], index=[0, 1000, T])      # minimum at the end
    assert _zoom_end([never], T) == (T, 0)
    assert _zoom_end([early, never], T) == (4_000, 1)    # the one that never turns: left out


def test_coinciding_curves_are_named_at_the_scale_they_coincide():
    steps = [0, 100, 1000, 100_000]
    none = pd.Series([0.0, -50.0, 0.0, 30_000.0], index=steps)
    same = none + 0.01                                   # hidden throughout
    close = none + pd.Series([0.0, 40.0, 40.0, 100.0], index=steps)  # hidden at full scale only
    other = none * 0.5                                   # far from it
    shown = [("no_transfer", ""), ("abstract_policy", "tau=100"), ("prediction", "novel"),
             ("shared_features", "")]
    labels = coinciding_labels(shown, dict(zip(shown, (none, same, close, other))), 1000)
    assert labels[shown[1]].endswith("(≈ no transfer, drawn under it)")
    assert labels[shown[2]].endswith("(≈ no transfer, at this scale; see the zoom)")
    assert labels[shown[3]] == "transfer by shared features"


def test_titles_name_the_environment_actually_used():
    grid_cfg = {"figure": {"title": "Grid world"},
                "env": {"family": "grid", "train_map": "/home/me/maps/mine.txt",
                        "test_map": "/home/me/maps/other.txt"}}
    assert figure_title(grid_cfg) == "Grid world, test map other.txt (trained in mine.txt)"
    grid_cfg["env"]["domain"] = "predtransfer.domains.grid"  # as configs now name it
    assert figure_title(grid_cfg) == "Grid world, test map other.txt (trained in mine.txt)"
    mg = {"figure": {"title": "Pair P1"},
          "env": {"family": "minigrid", "domain": "predtransfer.domains.minigrid",
                  "train_id": "MiniGrid-DistShift1-v0", "train_seed": 0,
                  "test_id": "MiniGrid-DistShift2-v0", "test_seed": 3}}
    assert figure_title(mg) == ("Pair P1, test layout MiniGrid-DistShift2-v0@3 (trained in "
                                "MiniGrid-DistShift1-v0@0)")
    net = {"figure": {"title": "Network routing"},
           "env": {"family": "network", "network": {"nodes": 128, "degree": 6, "seed": 3}}}
    assert figure_title(net) == "Network routing, 128 nodes, degree 6, network seed 3"
