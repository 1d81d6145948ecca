"""Plot helpers (matplotlib, an optional dependency: ``pip install sphi[plot]``).

>>> import sphi, sphi.plot
>>> r = sphi.load("runs/hydrostatic")                                    # doctest: +SKIP
>>> sphi.plot.probe(r, "P", reference=([0, 15], [2354.4, 2354.4]))       # doctest: +SKIP
>>> sphi.plot.snapshot(r, -1, field="pressure")                          # doctest: +SKIP
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def _col(series, name):
    return np.asarray(series[name])


def probe(result, name: Optional[str] = None, reference: Union[None, Tuple[Sequence[float], Sequence[float]], dict] = None,
          reference_label: str = "reference", ax=None):
    """Probe time series (all probes, or the one named) against optional reference data:
    a ``(times, values)`` pair or a dict with ``time`` and ``value`` arrays."""
    ax = _axes(ax)
    p = result.probes
    t = _col(p, "time")
    names = [name] if name else [c for c in (p.columns if hasattr(p, "columns") else p.keys()) if c != "time"]
    for n in names:
        ax.plot(t, _col(p, n), label=f"sphi {n}")
    if reference is not None:
        rt, rv = (reference["time"], reference["value"]) if isinstance(reference, dict) else reference
        ax.plot(rt, rv, "k--", label=reference_label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("probe")
    ax.legend()
    return ax


def energy(result, ax=None, which: Sequence[str] = ("kinetic",)):
    """Energy series (energy.csv columns: kinetic, potential, boundary_work) against time."""
    ax = _axes(ax)
    e = result.energy
    t = _col(e, "time")
    for w in which:
        ax.plot(t, _col(e, w), label=w)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("J (per unit depth)")
    ax.legend()
    return ax


def snapshot(result, i: int = -1, field: str = "pressure", ax=None, boundaries: bool = True, size: float = 2.0,
             axes: Optional[Tuple[int, int]] = None, slab: Optional[Tuple[int, float, float]] = None, **kw: Any):
    """Particles of snapshot ``i`` coloured by ``field`` (any scalar field, or a vector
    field's magnitude, e.g. ``velocity``); boundary particles in grey.

    A 3D run is drawn projected on ``axes`` (default ``(0, 2)``: x across, z up), all its
    particles or only those of a slab ``slab = (axis, centre, half_width)``, e.g.
    ``slab=(1, 0.15, 0.01)`` for the plane y = 0.15 m."""
    ax = _axes(ax)
    s = result.snapshot(i)
    pos, kind = s["position"], s["kind"]
    a, b = axes if axes is not None else (0, pos.shape[1] - 1)
    f = np.asarray(s[field])
    if f.ndim == 2:
        f = np.linalg.norm(f, axis=1)
    keep = np.ones(len(pos), dtype=bool)
    if slab is not None:
        k, centre, half = slab
        keep = np.abs(pos[:, k] - centre) <= half
    fluid = (kind == 0) & keep
    wall = (kind != 0) & keep
    if boundaries:
        ax.scatter(pos[wall, a], pos[wall, b], s=size, c="0.6")
    sc = ax.scatter(pos[fluid, a], pos[fluid, b], s=size, c=f[fluid], **kw)
    ax.figure.colorbar(sc, ax=ax, label=field)
    ax.set_aspect("equal")
    ax.set_title(f"t = {s['time']:.4g} s")
    return ax
