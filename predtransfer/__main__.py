"""``python -m predtransfer figure=fig3 [key=value ...]``: the command line (cli.py)."""
from .cli import entry

entry()
