"""`sphi.Case`: a validated case, built from a TOML file or a dict and changed key by key."""

from __future__ import annotations

import os
import shutil
import tempfile
import weakref
from typing import Any, Mapping, Optional, Union

import numpy as np

from . import _sphi

#: the columns of user-defined initial fields (docs/CASES.md, "Initial fields")
INITIAL_COLUMNS = ("x", "y", "u", "v", "p", "rho", "flag")

CaseError = _sphi.CaseError


class Case:
    """A simulation case (docs/CASES.md), always valid: every change is checked at once.

    >>> import sphi
    >>> c = sphi.Case.from_toml("cases/hydrostatic.toml")      # doctest: +SKIP
    >>> c.set("time.end", 0.1).set("sph.order", 1)             # doctest: +SKIP
    >>> c["time.end"]                                          # doctest: +SKIP
    0.1

    Invalid keys or values raise :class:`sphi.CaseError` naming the key.
    """

    def __init__(self, text: str, name: Union[str, None] = None):
        self._text = _sphi.case_normalize(text)
        if name is not None and "name" not in self.to_dict():
            self._text = _sphi.case_normalize(self._text, [f"name={_sphi.toml_literal(name)}"])

    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "Case":
        """Read a case file; the case is named after the file unless it sets ``name``."""
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        c = cls(text, name=os.path.splitext(os.path.basename(os.fspath(path)))[0])
        # an STL wall's file is relative to the case file's directory, as for `sphi CASE`
        base = os.path.dirname(os.path.abspath(os.fspath(path)))
        for k, w in enumerate(c.to_dict().get("wall", [])):
            f = (w.get("stl") or {}).get("file")
            if f and not os.path.isabs(f):
                c.set(f"wall.{k}.stl.file", os.path.join(base, f))
        return c

    @classmethod
    def from_str(cls, text: str) -> "Case":
        """A case from TOML text."""
        return cls(text)

    @classmethod
    def from_dict(cls, d: dict, initial: Optional[Mapping[str, Any]] = None) -> "Case":
        """A case from nested dicts in the structure of the TOML file::

            sphi.Case.from_dict({"domain": {"min": [0, 0], "max": [1, 1]}, ...})

        ``initial`` is a particle layout and its fields (arrays ``x``, ``y`` and any of
        ``u``, ``v``, ``p``, ``rho``, ``flag``) for a case without ``fluid`` blocks; see
        :meth:`set_initial`.
        """
        c = cls.__new__(cls)
        if initial is not None:
            d = dict(d)
            d["initial"] = {"file": c._write_initial(initial)}
        c._text = _sphi.case_from_dict(d)
        return c

    def particles(self) -> dict:
        """The fluid particles after set-up, in set-up order, as numpy arrays: ``position``
        and ``velocity`` (N×dim), ``x``, ``y`` (and ``z`` in 3D), ``pressure``, ``density``, ``mass``, ``flag``.
        Arrays for :meth:`set_initial` are indexed the same way::

            xy = case.particles()["position"]
            case.set_initial(u=-np.sin(2*np.pi*xy[:, 1]), v=np.sin(2*np.pi*xy[:, 0]))
        """
        return _sphi.case_particles(self._text)

    def set_initial(self, **columns: Any) -> "Case":
        """User-defined initial fields: one array per field, ``u``, ``v`` (velocity), ``p``,
        ``rho``, ``flag``, each as long as :meth:`particles` (where only one of p and ρ is
        given, the other follows from the equation of state; the mass is ρ Δx²). With ``x``
        and ``y`` the arrays are the fluid particles themselves, replacing the case's
        ``fluid`` blocks. Lengths, NaN and particles outside the domain raise
        :class:`sphi.CaseError`; the case is then unchanged. The arrays go to a CSV file
        that ``initial.file`` names and a run copies into its directory."""
        path = self._write_initial(columns)
        sets = [f"initial.file={_sphi.toml_literal(path)}"]
        if "x" in columns:
            sets.append("fluid=[]")
        text = _sphi.case_normalize(self._text, sets)
        _sphi.case_particles(text)  # lengths and positions are checked at set-up
        self._text = text
        return self

    def _write_initial(self, columns: Mapping[str, Any]) -> str:
        unknown = sorted(set(columns) - set(INITIAL_COLUMNS))
        if unknown:
            raise CaseError(f"`initial`: unknown column(s) {', '.join(unknown)} (known: {', '.join(INITIAL_COLUMNS)})")
        if not columns:
            raise CaseError("`initial`: give at least one column")
        names = [k for k in INITIAL_COLUMNS if k in columns]
        arrays = [np.asarray(columns[k], dtype=float).ravel() for k in names]
        lengths = {len(a) for a in arrays}
        if len(lengths) != 1:
            raise CaseError(f"`initial`: the arrays differ in length: {dict(zip(names, map(len, arrays)))}")
        tmp = getattr(self, "_tmpdir", None)
        if tmp is None:
            tmp = self._tmpdir = tempfile.mkdtemp(prefix="sphi-initial-")
            weakref.finalize(self, shutil.rmtree, tmp, True)
        self._initial_count = getattr(self, "_initial_count", 0) + 1
        path = os.path.join(tmp, f"initial{self._initial_count}.csv")
        # 17 significant digits: the doubles come back bit for bit
        np.savetxt(path, np.column_stack(arrays), delimiter=",", header=",".join(names), comments="", fmt="%.17g")
        return path

    def set(self, key: str, value: Any) -> "Case":
        """Set one value by dotted key (array entries by index: ``"probe.0.at"``); returns
        the case, so calls chain. Raises :class:`sphi.CaseError` and leaves the case
        unchanged if the key or value is invalid."""
        self._text = _sphi.case_normalize(self._text, [f"{key}={_sphi.toml_literal(value)}"])
        return self

    def __getitem__(self, key: str) -> Any:
        v: Any = self.to_dict()
        for part in key.split("."):
            if isinstance(v, list):
                v = v[int(part)]
            else:
                v = v[part]
        return v

    def to_toml(self) -> str:
        """The complete case as TOML (every default written out)."""
        return self._text

    def to_dict(self) -> dict:
        """The complete case as nested dicts and lists."""
        return _sphi.toml_to_dict(self._text)

    @property
    def name(self) -> str:
        return self.to_dict().get("name", "run")

    def __repr__(self) -> str:
        d = self.to_dict()
        return f"Case(name={d.get('name', 'run')!r}, end={d['time']['end']} s, order={d['sph']['order']})"
