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


def check_environment() -> None:
    """InputError for an environment the package cannot run under: numba's NUMBA_DISABLE_JIT
    leaves the kernels' StructRef states without their compiled constructors (they exist only
    in numba's compiled world), so every run would fail."""
    import os
    if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        raise InputError("NUMBA_DISABLE_JIT", "is not supported: the kernels' states are "
                         "numba StructRefs, which exist only compiled; unset it")


def write_failure(error: OSError) -> InputError | None:
    """The one line for a file that could not be written (a full or read-only file system, a
    capped file size, no permission), or None for another OSError."""
    import errno
    if error.errno not in (errno.ENOSPC, errno.EFBIG, errno.EROFS, errno.EACCES, errno.EPERM,
                           errno.EDQUOT):
        return None
    return InputError(str(error.filename or "a file"), f"cannot be written ({error.strerror}); "
                      "what was stored before is kept, and the same command resumes once it "
                      "can write")


def exit_status(prog: str, body) -> int:
    """A module's command line: 0 when ``body()`` returns, and 2, after the one line
    ``prog: error: where: problem`` on stderr, when it raises InputError (or cannot write a
    file: write_failure)."""
    try:
        check_environment()
        body()
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        failure = write_failure(e)
        if failure is None:
            raise
        print(f"{prog}: error: {failure}", file=sys.stderr)
        return 2
    return 0
