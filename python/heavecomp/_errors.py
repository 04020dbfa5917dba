"""The exceptions heavecomp raises, one per kind of the command line's exit codes."""

from __future__ import annotations

from typing import List, Optional, Tuple


class HeavecompError(Exception):
    """Base of heavecomp's own exceptions.

    Attributes:
        file: the study file the error is about, if any.
        errors: ``(key path, message)`` for every key the error names.
        exit_code: what ``heavecomp`` on the command line exits with for it.
    """

    exit_code = 1

    def __init__(self, message: str, file: Optional[str] = None, errors: Optional[List[Tuple[str, str]]] = None):
        super().__init__(message)
        self.file = file
        self.errors: List[Tuple[str, str]] = list(errors or [])

    @property
    def keys(self) -> List[str]:
        """The key paths the error names (``design[0](cylinder).cylinder.bore_mm``, …)."""
        return [k for k, _ in self.errors]


class StudyError(HeavecompError, ValueError):
    """The study cannot be taken: an unknown key, a missing or impossible value, a rule across
    keys broken, a design or case that is not there (exit code 2). Nothing was run."""

    exit_code = 2


class RunError(HeavecompError, RuntimeError):
    """The work failed: a run that cannot be built or diverged, an output that cannot be
    written (exit code 1)."""

    exit_code = 1
