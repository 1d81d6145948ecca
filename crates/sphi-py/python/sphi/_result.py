"""`sphi.run` and `sphi.load`: run a case and read its results as numpy arrays."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any, Dict, Iterator, Mapping, Optional, Union

import numpy as np

from . import _sphi
from ._case import Case

PathLike = Union[str, os.PathLike]


def _read_csv(path: Path):
    """A CSV series as a pandas DataFrame when pandas is installed, else a dict of numpy
    arrays (one per column)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    cols = {h: np.array([float(r[i]) for r in body if len(r) == len(header)]) for i, h in enumerate(header)}
    try:
        import pandas as pd  # optional
    except ImportError:
        return cols
    return pd.DataFrame(cols)


class Result:
    """The output directory of a run: series, summary and snapshots.

    >>> r = sphi.load("runs/hydrostatic")            # doctest: +SKIP
    >>> r.probes["P"][-1], r.summary["status"]       # doctest: +SKIP
    >>> for snap in r.snapshots():                   # one snapshot in memory at a time
    ...     print(snap["time"], snap["pressure"].max())
    """

    def __init__(self, directory: PathLike):
        self.dir = Path(directory)
        if not (self.dir / "particles.h5").exists():
            raise FileNotFoundError(f"{self.dir} holds no sphi run (no particles.h5)")
        self._index = None

    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json: case, particles by kind, steps, simulated and wall time, status."""
        return json.loads((self.dir / "summary.json").read_text())

    @property
    def probes(self):
        """probes.csv: ``time`` and one column per probe."""
        return _read_csv(self.dir / "probes.csv")

    @property
    def energy(self):
        """energy.csv: ``time``, ``kinetic``, ``potential``, ``boundary_work``, ``fluid_particles``."""
        return _read_csv(self.dir / "energy.csv")

    @property
    def case(self) -> Case:
        """The case that was run (with every default written out)."""
        return Case.from_str((self.dir / "case.toml").read_text())

    def _snapshots(self):
        # re-read each time: a running simulation appends snapshots
        return _sphi.snapshot_index(str(self.dir / "particles.h5"))

    @property
    def times(self) -> np.ndarray:
        """Simulated time of every snapshot."""
        return np.array([t for _, t, _ in self._snapshots()])

    def __len__(self) -> int:
        return len(self._snapshots())

    def snapshot(self, i: int) -> Dict[str, Any]:
        """Snapshot i (negative counts from the end) as a dict of numpy arrays:
        ``position`` (N, dim), ``velocity``, ``velocity_smoothed``, ``density``, ``pressure``,
        ``density_smoothed``, ``pressure_smoothed``, ``mass``, ``kind`` (0 fluid, 1 fixed
        boundary, 2 moving boundary, ...), ``flag``; plus ``time`` and ``step``."""
        idx = self._snapshots()
        name, t, step = idx[i]
        d: Dict[str, Any] = dict(_sphi.read_snapshot(str(self.dir / "particles.h5"), name))
        d["time"], d["step"] = t, step
        return d

    def snapshots(self) -> Iterator[Dict[str, Any]]:
        """Iterate over the snapshots, loading one at a time."""
        for i in range(len(self._snapshots())):
            yield self.snapshot(i)

    def __repr__(self) -> str:
        try:
            s = self.summary
            return f"Result({str(self.dir)!r}, status={s.get('status')!r}, t={s.get('simulated_time')})"
        except OSError:
            return f"Result({str(self.dir)!r})"


def load(run_dir: PathLike) -> Result:
    """Open the results of a run (written by ``sphi`` or :func:`sphi.run`)."""
    return Result(run_dir)


def resume(run_dir: PathLike, overrides: Optional[Mapping[str, Any]] = None, progress: bool = True, threads: Optional[int] = None) -> Result:
    """Continue the run in ``run_dir`` from its checkpoint (``checkpoint.h5``, written every
    ``output.checkpoint_every_minutes``, on Ctrl-C and when a run ends), appending to its
    outputs, and return its :class:`sphi.Result`::

        r = sphi.resume("runs/hydrostatic", overrides={"time.end": 30.0})

    With no overrides but ``time.end`` (and output keys) the result is bit-identical to a
    run that was never stopped, on any number of ``threads`` (as in :func:`sphi.run`).
    """
    sets = [f"{k}={_sphi.toml_literal(v)}" for k, v in (overrides or {}).items()]
    _sphi.resume_case(os.fspath(run_dir), sets, progress, threads)
    return Result(run_dir)


# `run` has a parameter named `resume`
_resume = resume


def run(
    case: Union[Case, PathLike, None] = None,
    out: Optional[PathLike] = None,
    overrides: Optional[Mapping[str, Any]] = None,
    progress: bool = True,
    resume: Optional[PathLike] = None,
    overwrite: bool = False,
    threads: Optional[int] = None,
) -> Result:
    """Run a case (a :class:`sphi.Case` or the path of a case file) and return its
    :class:`sphi.Result`.

    ``overrides`` maps dotted keys to values, like ``--set`` on the command line::

        r = sphi.run("cases/hydrostatic.toml", overrides={"time.end": 0.05})

    ``out`` defaults to the case's ``output.dir``, else ``runs/<case name>``; a directory
    that holds an earlier run's results raises FileExistsError unless ``overwrite=True``
    (or continue that run with ``sphi.resume``). The solver
    runs without the GIL. Ctrl-C stops it cleanly: a checkpoint and the last state are
    written, the summary says ``interrupted``, and KeyboardInterrupt is raised;
    ``sphi.load(out)`` reads what was written. A solver failure raises RuntimeError, with
    the results so far (and the last good state as a checkpoint) on disk.

    ``threads`` is the number of worker threads (default: ``RAYON_NUM_THREADS``, else one
    per core); the results are the same bits for any number.

    ``resume=RUN_DIR`` continues that run from its checkpoint instead (``case`` and ``out``
    are not given; ``overrides`` apply to the run's case, e.g. ``{"time.end": 30}``), as
    ``sphi resume RUN_DIR`` does; see :func:`sphi.resume`.
    """
    if resume is not None:
        if case is not None or out is not None:
            raise ValueError("give either a case (and out) or resume=RUN_DIR, not both")
        return _resume(resume, overrides=overrides, progress=progress, threads=threads)
    if case is None:
        raise TypeError("run() needs a case (a sphi.Case or a case file) or resume=RUN_DIR")
    if not isinstance(case, Case):
        case = Case.from_toml(case)
    # a copy, so that overrides leave the caller's case alone; `case` stays referenced
    # until the run ends (it owns the temporary file of set_initial's arrays)
    this = Case.from_str(case.to_toml())
    for k, v in (overrides or {}).items():
        this.set(k, v)
    d = this.to_dict()
    if out is None:
        out = d.get("output", {}).get("dir") or os.path.join("runs", d.get("name", "run"))
    _sphi.run_case(this.to_toml(), os.fspath(out), progress, overwrite, threads)
    return Result(out)
