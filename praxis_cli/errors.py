"""The one exception root of praxis and the exit codes the CLI maps errors to.

Every error praxis raises on purpose derives from :class:`PraxisError`. Each subclass also inherits a
builtin category (``ValueError``, ``LookupError``, ...) so callers can catch either, and carries the exit
code that ``praxis`` returns for it. Messages are one line: what was found, and what was expected.
"""

from __future__ import annotations

import difflib
import enum
from collections.abc import Iterable


class ExitCode(enum.IntEnum):
    """Documented process exit codes of the ``praxis`` command (see docs/CLI.md)."""

    OK = 0
    INTERNAL = 1
    USAGE = 2
    INVALID_INPUT = 3
    VERIFICATION_FAILED = 4
    BACKEND_UNAVAILABLE = 5
    TASK_FAILED = 6


class PraxisError(Exception):
    """Root of every error praxis raises on purpose."""

    exit_code: ExitCode = ExitCode.INTERNAL


class InvalidInputError(PraxisError, ValueError):
    """A file or argument given to praxis is unreadable, malformed or inconsistent."""

    exit_code = ExitCode.INVALID_INPUT


class SchemaError(InvalidInputError):
    """A skill file does not match the skill schema."""


class RecordingError(InvalidInputError):
    """A recording cannot be read as RGB-D frames."""


class UnknownNameError(PraxisError, LookupError):
    """A name (frame, joint, task, object, topic) is not among the valid ones."""

    exit_code = ExitCode.INVALID_INPUT

    def __init__(self, kind: str, name: str, valid: Iterable[str]) -> None:
        self.kind, self.name, self.valid = kind, name, sorted(valid)
        close = difflib.get_close_matches(name, self.valid, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        super().__init__(f"unknown {kind} {name!r}{hint} valid: {', '.join(self.valid)}")


class VerificationError(PraxisError, RuntimeError):
    """A skill or keyframe failed kinematic or hand verification."""

    exit_code = ExitCode.VERIFICATION_FAILED


class BackendUnavailableError(PraxisError, ConnectionError):
    """A simulator or robot backend cannot be started or reached."""

    exit_code = ExitCode.BACKEND_UNAVAILABLE


class TaskFailedError(PraxisError, RuntimeError):
    """A run ended without completing every step of its task."""

    exit_code = ExitCode.TASK_FAILED


__all__ = [
    "BackendUnavailableError",
    "ExitCode",
    "InvalidInputError",
    "PraxisError",
    "RecordingError",
    "SchemaError",
    "TaskFailedError",
    "UnknownNameError",
    "VerificationError",
]
