"""sphi — SPH-i, de-filtered smoothed particle hydrodynamics, from Python.

Run a case and read its results::

    >>> import sphi
    >>> r = sphi.run("cases/hydrostatic.toml", overrides={"time.end": 0.05})   # doctest: +SKIP
    >>> r.probes["P"][-1]                                                       # doctest: +SKIP
    >>> case = sphi.Case.from_toml("cases/hydrostatic.toml").set("sph.order", 1)  # doctest: +SKIP
    >>> sphi.load("runs/hydrostatic").snapshot(-1)["pressure"]                   # doctest: +SKIP

Filters (thesis ch. 3)::

    >>> import sphi, numpy as np
    >>> t = sphi.filter_moments(kernel="rational", p=9, order=4)
    >>> round(float(t["L_exact"][1]), 6)
    -0.034746
    >>> f = sphi.Filter("wendland-c2", dim=2)
    >>> round(float(f.w(np.array([0.0]))[0]), 12)  # 7/(4π)
    0.557042300822
"""

from ._sphi import KERNELS, Filter, __version__, filter_spectrum
from ._sphi import filter_moments as _filter_moments
from ._case import Case, CaseError
from ._result import Result, load, resume, run
from ._waves import StreamWave, stream_wave

__all__ = ["Case", "CaseError", "Result", "run", "resume", "load", "Filter", "filter_moments", "filter_spectrum", "KERNELS", "StreamWave", "stream_wave", "__version__"]

def filter_moments(kernel="rational", p=None, order=4, dim=2, deconvolution="exact", cutoff=None):
    """Moments of the exact and approximate deconvolution filters (thesis Fig 3.7).

    Returns a dict with numpy arrays ``J`` (J_k, 3.56), ``M`` (M_k, 3.58), ``L_exact``
    (L_k = M_k/Θ_k, 3.64), ``M_tilde`` (3.76) for k = 0..order, and ``L_approx`` of shape
    (order, order+1) with ``L_approx[n-1, k]`` the k-th moment of φ_n (3.80).

    ``p`` is the rational kernel's exponent (default 9); even p triggers a ``UserWarning``
    (app. B admits odd p only). Bad names or parameters raise ``ValueError``.

    >>> import sphi
    >>> t = sphi.filter_moments("rational", p=9, order=2)
    >>> t["L_approx"].shape
    (2, 3)
    """
    d = _filter_moments(kernel=kernel, p=p, order=order, dim=dim, deconvolution=deconvolution, cutoff=cutoff)
    if d["warnings"]:
        import warnings

        for w in d["warnings"]:
            warnings.warn(w, UserWarning, stacklevel=2)
    return d
