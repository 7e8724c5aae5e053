"""Exceptions of safeset: one class per C++ ``safeset::ErrorCode``.

Every error the C++ library diagnoses is raised as a subclass of :class:`Error` with the
message the CLI prints after ``safeset: error:``; ``code`` is the CLI exit code.
"""


class Error(Exception):
    """Base class; ``code`` is the exit code the CLI would return."""

    code = None

    def __init__(self, message, code=None):
        super().__init__(message)
        if code is not None:
            self.code = code


class InvalidInputError(Error, ValueError):
    """Malformed spec, dimension mismatch, NaN/Inf, empty or unbounded set (exit code 2)."""

    code = 2


class InfeasibleError(Error):
    """A program or algorithm has no solution, e.g. no safe set found (exit code 3)."""

    code = 3


class SolverError(Error):
    """A numerical back-end failed or returned an unusable answer (exit code 4)."""

    code = 4


class NotCertifiedError(Error):
    """A result failed its a-posteriori check, or a simulation violated the guarantee (exit code 5).

    From ``simulate(..., check=True)`` the exception carries the report as ``.report``.
    """

    code = 5


class IoError(Error, OSError):
    """A file could not be read or written (exit code 6)."""

    code = 6


class InternalError(Error, RuntimeError):
    """An invariant of safeset itself was violated, a bug (exit code 70)."""

    code = 70
