"""The exceptions matfit raises: each carries the file, the line and the
library's message (which names the expectation)."""
import re

# the library's status codes (include/matfit/error.h)
EINPUT, EIO, ENOMEM, EINVAL, ENOCONV, ESINGULAR, EDOMAIN = 1, 2, 3, 4, 5, 6, 7

_LOCATED = re.compile(r"^(?P<file>[^:\n]+?):(?P<line>\d+)(?::(?P<col>\d+))?: ")


class MatfitError(Exception):
    """A failure matfit reports: .message (as the library wrote it), .file
    and .line where it names them (else None), .code (the library's status)."""

    def __init__(self, message, file=None, line=None, code=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.code = code


class InputError(MatfitError, ValueError):
    """Bad input: a malformed file or array, a value an option does not
    take, a result the data cannot support."""


class MatfitIOError(MatfitError, OSError):
    """A file that cannot be opened, read or written."""


class ConvergenceError(MatfitError, RuntimeError):
    """A fit that did not converge: no parameters are given as if it had."""


def from_code(code, msg, path=None):
    """The exception for a status code and the library's message."""
    m = _LOCATED.match(msg)
    file = line = None
    if m:
        file, line = m.group("file"), int(m.group("line"))
    elif path is not None and msg.startswith(str(path) + ":"):
        file = str(path)
    elif ": " in msg:
        head = msg.split(": ", 1)[0]
        if "/" in head or "." in head:
            file = head
    if code == ENOMEM:
        return MemoryError(msg)
    cls = {EIO: MatfitIOError, ENOCONV: ConvergenceError}.get(code, InputError)
    return cls(msg, file=file, line=line, code=code)
