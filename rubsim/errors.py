"""The project's input-error types: what the command line reports as one ``error:`` line.

Anything raised as (a subclass of) :class:`InputError` is a mistake in what the user gave —
an option, a rig file, a results file, an output path — and its message is a whole sentence
naming the field and the reason. The command line prints it on one line and exits with code 2.
Every other exception is a bug in rubsim and is reported as an internal error (exit code 1).

Subclass :class:`InputError` for a new kind of input; it derives from :class:`ValueError`
so callers that catch ``ValueError`` keep working.
"""

from __future__ import annotations


class InputError(ValueError):
    """Input that cannot be used; the message names the field and the reason."""


class ResultsFileError(InputError):
    """A results file that cannot be read as a rubsim run (missing, corrupt, too large)."""


class OutputPathError(InputError):
    """A destination (``--out``, ``--plot``) that cannot receive the file or folder."""
