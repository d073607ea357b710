"""Environment families. Each compiles a task into a TabularEnv or steps it itself."""
from pathlib import Path

from ..errors import InputError


def resolve_file(name_or_path: str, shipped_dir: Path, suffix: str, what: str) -> Path:
    """A shipped file by name (``train``...) in ``shipped_dir``, or a path to the user's own."""
    shipped = shipped_dir / f"{name_or_path}{suffix}"
    if shipped.is_file():
        return shipped
    path = Path(name_or_path).expanduser()
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in shipped_dir.glob(f"*{suffix}")))
        raise InputError(str(name_or_path), f"no such {what} file (shipped: {known})")
    return path


def read_text(path: Path, where: str) -> str:
    """A map's or enclosure's text, or InputError naming ``where`` (binary, unreadable)."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise InputError(where, f"not a text file (byte {e.object[e.start]:#04x} at offset "
                                f"{e.start} is not UTF-8)") from None
    except OSError as e:
        raise InputError(where, f"cannot be read ({e.strerror or e})") from None
