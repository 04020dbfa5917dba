"""heavecomp from Python: offshore hydraulic heave compensation studies, simulated by the Rust
library that the ``heavecomp`` command line runs.

>>> import heavecomp
>>> study = heavecomp.load_study("studies/tms_rotational.toml")
>>> run = study.simulate(design="pd-ff-tension")[0]
>>> run.summary["load_error_m"]["rms"]        # m, as summary.json
>>> run.series["p1_bar"]                       # NumPy array, bar
>>> study.set("controller.tension_gain", 1.5, design="pd-ff-tension").simulate()

Units are SI inside, and every key and column name carries its unit (``_m``, ``_bar``,
``_lpm``, ...) as the study file and the CSV do. Errors are :class:`StudyError` (bad input:
the CLI's exit code 2) and :class:`RunError` (failed work: exit code 1); Ctrl-C stops a run as
the CLI's does (nothing half-written) and raises ``KeyboardInterrupt``. Rust releases the
interpreter lock while it works.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Optional, Union

from . import _heavecomp
from ._errors import HeavecompError, RunError, StudyError

__all__ = ["load_study", "run", "Study", "Run", "HeavecompError", "StudyError", "RunError", "__version__"]
__version__ = _heavecomp.version()

PathLike = Union[str, "os.PathLike[str]"]


class Run:
    """One simulated design × case.

    Attributes:
        design: the design's name.
        case: the load case's name (``None`` for a rig).
        sea: the ``[scatter]`` sea it ran on (``None``: the study's one sea).
        summary: ``summary.json`` as a dict (the same keys and numbers).
        columns: the time series' column names, in order, each ending in its unit.
        series: one NumPy array (float64) per column, at ``output_interval_s``, full precision
            (the CSV rounds to 10 significant digits; ``timeseries.parquet`` holds the CSV's).
    """

    def __init__(self, raw: Dict[str, Any]):
        self.design: str = raw["design"]
        self.case: Optional[str] = raw["case"]
        self.sea: Optional[str] = raw["sea"]
        self.summary: Dict[str, Any] = raw["summary"]
        self.columns: List[str] = raw["columns"]
        self.series: Dict[str, Any] = raw["series"]

    def __repr__(self) -> str:
        return f"Run(design={self.design!r}, case={self.case!r}, rows={len(self.series[self.columns[0]])})"

    def to_pandas(self):
        """The time series as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({c: self.series[c] for c in self.columns}, copy=False)

    def to_polars(self):
        """The time series as a polars DataFrame (needs polars)."""
        import polars as pl

        return pl.DataFrame({c: self.series[c] for c in self.columns})


class Study:
    """A loaded, checked study. Immutable: :meth:`set` gives a new study.

    Key paths are those of ``[[variable]]`` and ``[[sweep]]``: ``cylinder.bore_mm``,
    ``controller.kp_v_per_m`` (a key of a design), ``case.<name>.depth_m`` (of a case),
    ``sea.hs_m`` (of the study).
    """

    def __init__(self, inner: "_heavecomp.Study"):
        self._inner = inner

    @property
    def name(self) -> str:
        """``[study] name``."""
        return self._inner.name

    @property
    def path(self) -> str:
        """Where the study came from."""
        return str(self._inner.path)

    @property
    def designs(self) -> List[str]:
        """The designs' names."""
        return self._inner.designs

    @property
    def cases(self) -> List[str]:
        """The load cases' names."""
        return self._inner.cases

    @property
    def tasks(self) -> List[str]:
        """``[study] tasks``."""
        return self._inner.tasks

    def __repr__(self) -> str:
        return f"Study({self.name!r}, designs={self.designs}, cases={self.cases})"

    def _design(self, design: Optional[str]) -> str:
        if design is not None:
            return design
        if len(self.designs) == 1:
            return self.designs[0]
        return self.designs[0] if self.designs else ""

    def get(self, key: str, design: Optional[str] = None) -> Any:
        """The value of ``key`` in ``design`` (default: the first design): as the study file
        sets it, else its declared default (``None``: unset). Raises :class:`StudyError` for a
        key the study does not have."""
        return self._inner.get(key, self._design(design))

    def set(self, key: str, value: Any, design: Optional[str] = None) -> "Study":
        """A new study with ``key`` set to ``value`` in ``design`` (default: the first design),
        checked as the study file is: :class:`StudyError` names the key it cannot take."""
        return Study(self._inner.with_value(key, value, self._design(design)))

    def simulate(
        self, design: Optional[str] = None, case: Optional[str] = None, threads: Optional[int] = None
    ) -> List[Run]:
        """Simulates every design × case (or the named ones) on ``threads`` threads (default:
        all cores; the numbers do not depend on it)."""
        return [Run(r) for r in self._inner.simulate(design, case, threads)]

    def inspect(self) -> List[Dict[str, Any]]:
        """The static and linear figures of every design × case (``inspect.json``)."""
        return self._inner.inspect()

    def size(self, out: PathLike) -> Dict[str, Any]:
        """Sizes every design with a ``[design.sizing]`` table into ``out``; ``sizing.json``."""
        self._inner.run_task("size", os.fspath(out))
        return _read_json(os.path.join(os.fspath(out), "sizing.json"))

    def optimise(
        self,
        out: PathLike,
        progress: Optional[Callable[[int], None]] = None,
        threads: Optional[int] = None,
    ) -> Dict[str, Any]:
        """Runs ``[optimise]`` into ``out`` (its checkpoint, evaluations, report), calling
        ``progress(evaluations)`` as evaluations finish; ``optimise.json``."""
        self._inner.run_task("optimise", os.fspath(out), progress, threads)
        return _read_json(os.path.join(os.fspath(out), "optimise.json"))

    def to_toml(self) -> str:
        """The study as TOML text, with what :meth:`set` changed."""
        return self._inner.to_toml()


def _read_json(path: str) -> Dict[str, Any]:
    import json

    with open(path, encoding="utf-8") as f:
        return json.load(f)


def load_study(source: Union[PathLike, str]) -> Study:
    """Loads a study from a ``.toml`` file or from TOML text, checked before anything runs:
    :class:`StudyError` lists every key it cannot take, with the file and key path."""
    if isinstance(source, os.PathLike):
        source = os.fspath(source)
    return Study(_heavecomp.Study.load(source))


def run(
    path: PathLike,
    out: Optional[PathLike] = None,
    progress: Optional[Callable[[int], None]] = None,
    threads: Optional[int] = None,
) -> List[str]:
    """What ``heavecomp run PATH --out OUT`` does: every task of the study file and its report
    (default ``out``: ``reports/<stem>/``); the lines the CLI prints."""
    return _heavecomp.run(os.fspath(path), None if out is None else os.fspath(out), progress, threads)
