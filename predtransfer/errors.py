"""One error type for bad input, reported as one line without a traceback."""
import sys


class InputError(ValueError):
    """Bad user input: a malformed map, an unknown method, an impossible config value.

    The message names the file or config key and the problem, in one line.
    """

    def __init__(self, where: str, problem: str):
        self.where = where
        self.problem = problem
        super().__init__(f"{where}: {problem}")


def exit_status(prog: str, body) -> int:
    """A module's command line: 0 when ``body()`` returns, and 2, after the one line
    ``prog: error: where: problem`` on stderr, when it raises InputError."""
    try:
        body()
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    return 0
