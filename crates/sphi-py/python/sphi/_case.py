"""`sphi.Case`: a validated case, built from a TOML file or a dict and changed key by key."""

from __future__ import annotations

import os
from typing import Any, Union

from . import _sphi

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
        return cls(text, name=os.path.splitext(os.path.basename(os.fspath(path)))[0])

    @classmethod
    def from_str(cls, text: str) -> "Case":
        """A case from TOML text."""
        return cls(text)

    @classmethod
    def from_dict(cls, d: dict) -> "Case":
        """A case from nested dicts in the structure of the TOML file::

            sphi.Case.from_dict({"domain": {"min": [0, 0], "max": [1, 1]}, ...})
        """
        c = cls.__new__(cls)
        c._text = _sphi.case_from_dict(d)
        return c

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
