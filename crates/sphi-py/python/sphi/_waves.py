"""Steady nonlinear waves: the wave a ``profile = "stream-function"`` piston makes."""

import numpy as np

from ._sphi import stream_wave as _stream_wave


class StreamWave:
    """A steady periodic wave of period T (or wavelength L) and height H on still depth h0 (Fourier
    approximation, docs/THEORY.md "Stream-function wavemaker"), as the stream-function
    piston makes it.

    Attributes: ``wavelength``, ``k``, ``celerity`` (c, fixed frame, no net mass flux),
    ``frame_speed`` (Stokes' first-definition celerity), ``stroke`` (the piston's),
    ``linear_stroke`` ((8.4) with (8.5), for comparison), ``coefficients`` (η above the bed
    = Σ_j e_j cos(j k X)), ``stream_coefficients`` (B_j of the stream function),
    ``bernoulli`` (R), ``x_start`` (the phase at the paddle at t = 0).

    >>> import sphi
    >>> w = sphi.stream_wave(2.7, 0.2, 0.0758)      # Table 8.2 case 2
    >>> round(w.stroke, 4), round(w.linear_stroke, 4)
    (0.1715, 0.2264)
    >>> round(float(w.eta(0.0, 0.0)), 12)            # the paddle starts at the mean level
    0.0
    """

    def __init__(self, period, depth, height, g=9.81, modes=24, wavelength=None):
        period = None if period is None else float(period)
        wavelength = None if wavelength is None else float(wavelength)
        d = _stream_wave(period, float(depth), float(height), float(g), int(modes), wavelength)
        self.depth, self.height, self.g = float(depth), float(height), float(g)
        # the series itself is evaluated by sphi-core (the piston's own implementation)
        self._series = d.pop("series")
        for key, value in d.items():
            setattr(self, key, value)

    def _crest_frame(self, x, t, *more):
        """X = x − c t + X_up (from a crest, in the wave's frame), broadcast with the other
        arrays and flattened for the series; and the broadcast shape (`[()]` on the result
        gives a numpy scalar for scalar arguments, as numpy's own functions do)."""
        x, t = np.asarray(x, dtype=float), np.asarray(t, dtype=float)
        arrays = np.broadcast_arrays(x - self.celerity * t + self.x_start, *(np.asarray(a, dtype=float) for a in more))
        return [np.ascontiguousarray(a).ravel() for a in arrays], arrays[0].shape

    def eta(self, x, t):
        """Surface elevation above still water at distance x (m) from the paddle's start
        position and time t (s), once the wave has arrived; numpy broadcasting."""
        (big_x,), shape = self._crest_frame(x, t)
        return self._series.elevation(big_x).reshape(shape)[()]

    def velocity(self, x, y, t):
        """Velocity (u, v) (m/s) in the flume at x from the paddle's start, y above the bed
        (inside the water) and time t; numpy broadcasting."""
        (big_x, y), shape = self._crest_frame(x, t, y)
        u, v = self._series.velocity(big_x, y)
        return u.reshape(shape)[()], v.reshape(shape)[()]

    def pressure(self, x, y, t, rho=1000.0):
        """Gauge pressure (Pa) at x, y, t inside the water: Bernoulli in the wave's frame,
        ρ (R − g y − ½|u − c|²).

        >>> import sphi
        >>> w = sphi.stream_wave(2.7, 0.2, 0.0758)
        >>> x = 1.234
        >>> bool(abs(w.pressure(x, w.depth + w.eta(x, 0.0), 0.0)) < 0.1)   # the surface
        True
        """
        (big_x, y), shape = self._crest_frame(x, t, y)
        return rho * self._series.pressure_over_density(big_x, y).reshape(shape)[()]

    def __repr__(self):
        return f"StreamWave(T={self.period}, h0={self.depth}, H={self.height}: L={self.wavelength:.4f} m, c={self.celerity:.4f} m/s, S={self.stroke:.4f} m)"


def stream_wave(period, depth, height, g=9.81, modes=24, wavelength=None):
    """The :class:`StreamWave` of period T (s), still depth h0 (m) and height H (m); with
    ``period=None`` and ``wavelength=L`` the wave of that length (a periodic box's, as
    ``initial.field = "stream-wave"`` sets it up). Raises ``ValueError`` for bad arguments
    or a height above the breaking limit.

    >>> import sphi
    >>> w = sphi.stream_wave(None, 0.5, 0.1, wavelength=3.14159)
    >>> round(w.period, 4), round(w.wavelength, 5)
    (1.6172, 3.14159)
    """
    return StreamWave(period, depth, height, g, modes, wavelength)
