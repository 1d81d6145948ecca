"""Steady nonlinear waves: the wave a ``profile = "stream-function"`` piston makes."""

import numpy as np

from ._sphi import stream_wave as _stream_wave


class StreamWave:
    """A steady periodic wave of period T and height H on still depth h0 (Fourier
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

    def __init__(self, period, depth, height, g=9.81, modes=24):
        d = _stream_wave(float(period), float(depth), float(height), float(g), int(modes))
        self.period, self.depth, self.height, self.g = float(period), float(depth), float(height), float(g)
        for key, value in d.items():
            setattr(self, key, value)

    def eta(self, x, t):
        """Surface elevation above still water at distance x (m) from the paddle's start
        position and time t (s), once the wave has arrived; numpy broadcasting."""
        x, t = np.asarray(x, dtype=float), np.asarray(t, dtype=float)
        phase = self.k * (x - self.celerity * t + self.x_start)
        j = np.arange(1, len(self.coefficients))
        return np.sum(self.coefficients[1:] * np.cos(np.multiply.outer(phase, j)), axis=-1)

    def _phase(self, x, t):
        return self.k * (np.asarray(x, dtype=float) - self.celerity * np.asarray(t, dtype=float) + self.x_start)

    def _frame_velocity(self, phase, y):
        """(u − c, v) at phase k X and height y above the bed (the wave's frame)."""
        y = np.asarray(y, dtype=float)
        u, v = -self.frame_speed + 0.0 * (phase + y), 0.0 * (phase + y)
        for j, b in enumerate(self.stream_coefficients, start=1):
            jk = j * self.k
            # cosh(jk y)/cosh(jk D), sinh(jk y)/cosh(jk D) without overflow in deep water
            s = np.exp(jk * (y - self.depth)) / (1.0 + np.exp(-2.0 * jk * self.depth))
            ey = np.exp(-2.0 * jk * y)
            u = u + b * jk * s * (1.0 + ey) * np.cos(j * phase)
            v = v + b * jk * s * (1.0 - ey) * np.sin(j * phase)
        return u, v

    def velocity(self, x, y, t):
        """Velocity (u, v) (m/s) in the flume at x from the paddle's start, y above the bed
        (inside the water) and time t; numpy broadcasting."""
        u, v = self._frame_velocity(self._phase(x, t), y)
        return u + self.celerity, v

    def pressure(self, x, y, t, rho=1000.0):
        """Gauge pressure (Pa) at x, y, t inside the water: Bernoulli in the wave's frame,
        ρ (R − g y − ½|u − c|²).

        >>> import sphi
        >>> w = sphi.stream_wave(2.7, 0.2, 0.0758)
        >>> x = 1.234
        >>> bool(abs(w.pressure(x, w.depth + w.eta(x, 0.0), 0.0)) < 0.1)   # the surface
        True
        """
        u, v = self._frame_velocity(self._phase(x, t), y)
        return rho * (self.bernoulli - self.g * np.asarray(y, dtype=float) - 0.5 * (u * u + v * v))

    def __repr__(self):
        return f"StreamWave(T={self.period}, h0={self.depth}, H={self.height}: L={self.wavelength:.4f} m, c={self.celerity:.4f} m/s, S={self.stroke:.4f} m)"


def stream_wave(period, depth, height, g=9.81, modes=24):
    """The :class:`StreamWave` of period T (s), still depth h0 (m) and height H (m).
    Raises ``ValueError`` for bad arguments or a height above the breaking limit."""
    return StreamWave(period, depth, height, g, modes)
