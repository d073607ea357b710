"""schema.check, the one check of every config key, on a hand-made schema: each kind of
declaration against values right and wrong, with the message worked out here."""
import dataclasses
from typing import Dict, List, Optional

import pytest
from omegaconf import OmegaConf

from predtransfer.errors import InputError
from predtransfer.schema import check, help_lines, key


@dataclasses.dataclass
class Inner:
    rate: float = key("a rate in (0, 1]", lo=0, hi=1, lo_open=True)


@dataclasses.dataclass
class Toy:
    count: int = key("a count", lo=1)
    name: str = key("one of two", choices=("a", "b"))
    flags: List[str] = key("each one of two", choices=("x", "y"), min_items=1)
    sizes: List[float] = key("positive sizes", each={"lo": 0, "lo_open": True})
    inner: Inner = dataclasses.field(default_factory=Inner)
    maybe: Optional[int] = key("an optional count", lo=0, default=None)
    table: Dict[str, List[str]] = key("name -> strings", default_factory=dict)


GOOD = {"count": 3, "name": "a", "flags": ["x", "y"], "sizes": [0.5, 2.0],
        "inner": {"rate": 1.0}, "maybe": None, "table": {"k": ["v"]}}


@pytest.mark.parametrize("change, where, problem", [
    ({"count": 0}, "toy.count", "must be >= 1, got 0"),
    ({"count": 2.5}, "toy.count", "must be a whole number, got 2.5"),
    ({"count": True}, "toy.count", "must be a number, got True"),
    ({"name": "c"}, "toy.name", "unknown value 'c' (known: a, b)"),
    ({"flags": []}, "toy.flags", "must not be empty"),
    ({"flags": ["x", "z"]}, "toy.flags", "unknown value 'z' (known: x, y)"),
    ({"sizes": [1.0, 0.0]}, "toy.sizes", "must be > 0, got 0"),
    ({"inner": {"rate": 0.0}}, "toy.inner.rate", "must be > 0, got 0"),
    ({"inner": {"rate": 1.5}}, "toy.inner.rate", "must be <= 1, got 1.5"),
    ({"inner": {"rat": 0.5}}, "toy.inner.rat", "no such key (did you mean toy.inner.rate?)"),
    ({"maybe": -1}, "toy.maybe", "must be >= 0, got -1"),
    ({"coutn": 1}, "toy.coutn", "no such key (did you mean toy.count?)"),
    ({"table": {"k": "v"}}, "toy.table.k", "must be a list, got 'v'"),
])
def test_each_declaration_gives_its_one_line(change, where, problem):
    with pytest.raises(InputError) as e:
        check({**GOOD, **change}, Toy, "toy")
    assert (e.value.where, e.value.problem) == (where, problem)


def test_a_right_config_passes_and_defaults_may_be_left_out():
    check(GOOD, Toy, "toy")
    check(OmegaConf.create(GOOD), Toy, "toy")  # a DictConfig as a dict
    check({k: v for k, v in GOOD.items() if k not in ("maybe", "table")}, Toy, "toy")
    with pytest.raises(InputError, match="missing"):
        check({k: v for k, v in GOOD.items() if k != "count"}, Toy, "toy")


def test_every_key_has_its_help_line():
    assert help_lines(Toy, "toy")[:2] == [("toy.count", "a count"), ("toy.name", "one of two")]
    assert ("toy.inner.rate", "a rate in (0, 1]") in help_lines(Toy, "toy")
