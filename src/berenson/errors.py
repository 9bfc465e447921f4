"""The one exception type for user mistakes (bad files, bad options).

The command line prints these as a single line and exits non-zero, without a traceback.
"""

from __future__ import annotations


class BerensonError(Exception):
    """A user-facing error: the message names the file (or option) and the problem."""

    def __init__(self, message: str, *, path: object | None = None) -> None:
        self.path = path
        super().__init__(f"{path}: {message}" if path is not None else message)
