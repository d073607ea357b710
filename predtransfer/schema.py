"""Config value checks that raise InputError naming the key (used by every validate)."""
from .errors import InputError


def need(cond, key, problem) -> None:
    if not cond:
        raise InputError(key, problem)


def number(cfg_node, key, path, lo=None, hi=None, integer=False, lo_open=False):
    """cfg_node[key] as a checked number; ``path`` is the node's dotted name for messages."""
    value = cfg_node[key]
    where = f"{path}.{key}"
    shown = f"{value:g}" if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else repr(value)
    need(isinstance(value, (int, float)) and not isinstance(value, bool), where,
         f"must be a number, got {value!r}")
    if integer:
        need(float(value).is_integer(), where, f"must be a whole number, got {shown}")
    if lo is not None:
        need(value > lo if lo_open else value >= lo, where,
             f"must be {'>' if lo_open else '>='} {lo}, got {shown}")
    if hi is not None:
        need(value <= hi, where, f"must be <= {hi}, got {shown}")
    return value
