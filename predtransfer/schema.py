"""The one way a config key is declared and checked.

Each key is declared once, as a field of a dataclass: its type, and with ``key()`` its one-line
help and what values it takes (bounds, choices), as the field's metadata. The values live in
conf/ (the dataclass holds none). Hydra reads the dataclasses as structured configs, so a
mistyped key or a value of the wrong type stops at composition; ``check(node, schema, path)``
checks the rest, the keys Hydra cannot see (an environment family's own ``env`` block, and
keys added with ``+``) included, and raises one InputError line naming the key.
"""
import dataclasses
import difflib
import math
import typing
from dataclasses import MISSING as NO_DEFAULT

from omegaconf import MISSING, DictConfig, ListConfig, OmegaConf

from .errors import InputError


def key(help: str, *, lo=None, hi=None, lo_open=False, choices=None, each=None,
        min_items=0, default=MISSING, default_factory=NO_DEFAULT):
    """A config key's dataclass field.

    ``help``: what the key is, one line (``--help`` shows it); ``lo``, ``hi``: a number's
    bounds (``lo_open``: strictly above lo); ``choices``: the values a string (or each string of
    a list) may take; ``each``: the bounds of each number of a list, as a dict of lo, hi,
    lo_open; ``min_items``: the fewest items of a list. The value is MISSING (conf/ gives it)
    unless ``default`` or ``default_factory`` gives the value of a key conf/ may leave out.
    """
    meta = {"help": help, "lo": lo, "hi": hi, "lo_open": lo_open, "choices": choices,
            "each": each or {}, "min_items": min_items}
    if default_factory is not NO_DEFAULT:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def need(cond, where, problem) -> None:
    """InputError(where, problem) unless ``cond``."""
    if not cond:
        raise InputError(where, problem)


def _shown(value) -> str:
    return f"{value:g}" if _is_number(value) else repr(value)


INT64_MAX = 2 ** 63 - 1


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def number(value, where, lo=None, hi=None, integer=False, lo_open=False):
    """``value`` checked as a number (a whole one with ``integer``) within its bounds."""
    need(_is_number(value), where, f"must be a number, got {value!r}")
    shown = _shown(value)
    need(not math.isnan(value), where, "must be a number, got nan")
    if integer:
        need(float(value).is_integer(), where, f"must be a whole number, got {shown}")
        # the kernels hold whole numbers as 64-bit integers
        need(abs(value) <= INT64_MAX, where, f"must be at most {INT64_MAX:,} in size (a 64-bit "
             f"integer), got {shown}")
    if lo is not None:
        need(value > lo if lo_open else value >= lo, where,
             f"must be {'>' if lo_open else '>='} {lo}, got {shown}")
    if hi is not None:
        need(value <= hi, where, f"must be <= {hi}, got {shown}")
    return value


def _choice(value, choices, where) -> None:
    need(value in choices, where,
         f"unknown value {value!r} (known: {', '.join(map(str, choices))})")


def _items(node):
    """(key, value) of a mapping, a DictConfig's values as plain data (a missing value as
    MISSING, without raising)."""
    if isinstance(node, DictConfig):
        return [(k, MISSING if OmegaConf.is_missing(node, k) else node[k]) for k in node]
    return list(node.items())


def unknown_key(where: str, name: str, known) -> InputError:
    """The one line for a key that no schema declares, naming the keys close to it."""
    close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.6)
    prefix = where[: -len(name)]
    hint = (f" (did you mean {', '.join(prefix + c for c in close)}?)" if close
            else f" (its keys: {', '.join(known)})")
    return InputError(where, f"no such key{hint}")


def check(node, schema, path: str = "") -> None:
    """Check a config node (a DictConfig or a plain mapping) against the dataclass ``schema``:
    no key it does not declare, none missing, each value of its type, within its bounds and
    choices. ``path``: the node's dotted name ("env"), for the messages."""
    fields = {f.name: f for f in dataclasses.fields(schema)}
    values = dict(_items(node))
    for name in values:
        if name not in fields:
            raise unknown_key(f"{path}.{name}" if path else name, name, fields)
    for name, f in fields.items():
        where = f"{path}.{name}" if path else name
        if name not in values:
            has_default = f.default_factory is not NO_DEFAULT or f.default not in (NO_DEFAULT,
                                                                                    MISSING)
            need(has_default, where, "missing")
            continue
        value = values[name]
        need(value is not MISSING and value != MISSING, where, "missing: give it a value")
        _check_value(value, f.type, f.metadata, where)


def _check_value(value, typ, meta, where) -> None:
    origin, args = typing.get_origin(typ), typing.get_args(typ)
    if typ is typing.Any:
        return
    if origin is typing.Union:  # Optional[X]
        if value is None:
            return
        typ = next(a for a in args if a is not type(None))
        origin, args = typing.get_origin(typ), typing.get_args(typ)
    if dataclasses.is_dataclass(typ):
        need(isinstance(value, (dict, DictConfig)), where,
             f"must be a mapping of {', '.join(f.name for f in dataclasses.fields(typ))}, "
             f"got {value!r}")
        check(value, typ, where)
    elif origin in (list, typing.List):
        need(isinstance(value, (list, tuple, ListConfig)), where,
             f"must be a list, got {value!r}")
        need(len(value) >= meta.get("min_items", 0), where, "must not be empty")
        item_meta = {**meta.get("each", {}), "choices": meta.get("choices")}
        for item in value:
            _check_scalar(item, args[0] if args else typing.Any, item_meta, where)
    elif origin in (dict, typing.Dict):
        need(isinstance(value, (dict, DictConfig)), where, f"must be a mapping, got {value!r}")
        for k, v in _items(value):
            _check_value(v, args[1] if args else typing.Any, {}, f"{where}.{k}")
    else:
        _check_scalar(value, typ, meta, where)


def _check_scalar(value, typ, meta, where) -> None:
    if typ is typing.Any:
        return
    if typ is bool:
        need(isinstance(value, bool), where, f"must be true or false, got {value!r}")
    elif typ in (int, float):
        number(value, where, meta.get("lo"), meta.get("hi"), integer=typ is int,
               lo_open=meta.get("lo_open", False))
    elif typ is str:
        need(isinstance(value, str), where, f"must be a string, got {value!r}")
    if meta.get("choices") is not None:
        _choice(value, meta["choices"], where)


def help_lines(schema, path: str = "") -> list:
    """(dotted key, help) of every key of a schema, nested ones included."""
    out = []
    for f in dataclasses.fields(schema):
        where = f"{path}.{f.name}" if path else f.name
        typ = f.type
        if typing.get_origin(typ) is typing.Union:
            typ = next(a for a in typing.get_args(typ) if a is not type(None))
        if dataclasses.is_dataclass(typ):
            out += help_lines(typ, where)
        elif f.metadata.get("help"):
            out.append((where, f.metadata["help"]))
    return out
