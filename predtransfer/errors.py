"""One error type for bad input, reported as one line without a traceback."""


class InputError(ValueError):
    """Bad user input: a malformed map, an unknown method, an impossible config value.

    The message names the file or config key and the problem, in one line.
    """

    def __init__(self, where: str, problem: str):
        self.where = where
        self.problem = problem
        super().__init__(f"{where}: {problem}")
