"""Numerical inverse Laplace transforms for a user's transform.

``invert(func, t, method=...)`` evaluates ``func`` once, vectorised, on the
nodes that the C core lays out, and sums in C:

- "window" (default via "auto"): one node set for every t in a window
  [tmin, tmax] with tmax/tmin <= 2000 (several windows if needed): a Bromwich
  segment Re s = sigma0 up to Im s = Omega, then a ray into the left
  half-plane, Gauss-Legendre panels.  Requires every singularity to satisfy
  Re p <= sigma_max and, if Re p < 0 near the axis, |Im p| <= omega_max; a
  singularity above Omega in the left half-plane must lie left of the ray
  (angle ``theta``, default 160 degrees) or be passed as ``poles``.
- "talbot": Talbot's contour per time point (fixed Talbot of Abate-Valko with
  nu lifted above omega_max); excellent for short times, fails once
  omega_max t is large (its contour cannot stay near the axis).
- "durbin": Fourier series on the Bromwich line (period 2T, T = tmax), its
  partial sums accelerated by Wynn's epsilon algorithm (Pade in e^{i pi t/T},
  as in Crump and de Hoog); 161 transform values serve every t.
- "qawf": the Bromwich integral in its cosine form by GSL QAWF (reference;
  slow; calls func one point at a time).

Every method can return an error estimate (``error=True``); a result whose
estimate exceeds ``tol`` times max|f| raises AccuracyWarning, or
AccuracyError with ``strict=True``.
"""
from __future__ import annotations

import warnings

import numpy as np

from . import _core
from . import _validate as V
from .history import AccuracyWarning

__all__ = ["invert", "AccuracyError", "WINDOW_RATIO"]

WINDOW_RATIO = 2000.0


class AccuracyError(ValueError):
    """The requested tolerance cannot be met by the chosen method."""


def _call(func, s):
    out = np.asarray(func(s))
    if out.shape != s.shape:
        try:
            out = np.broadcast_to(out, s.shape)
        except ValueError:
            raise ValueError(f"func must return an array of shape {s.shape}, got {out.shape}") from None
    out = out.astype(np.complex128)
    if not np.all(np.isfinite(out)):
        bad = s[~np.isfinite(out)][0]
        raise ValueError(f"func returned a non-finite value at s = {bad}: is a singularity on the contour? "
                         "check sigma_max / omega_max")
    return out


def invert(func, t, method="auto", tol=1e-10, sigma_max=0.0, omega_max=0.0, poles=(), error=False,
           strict=False, level=2, M=None, N=None, theta=None):
    """Inverse Laplace transform f(t) of a real-valued function's transform F(s).

    Parameters
    ----------
    func : callable
        Vectorised F: takes a 1-D complex array s [1/s], returns F(s) of the same shape.
        F must be real on the real axis (f real) and analytic right of Re s = sigma_max.
    t : array_like [s], > 0.
    method : "auto", "window", "talbot", "durbin", "qawf".
    tol : float
        Target error relative to max|f| (used to choose M/N and to warn).
    sigma_max, omega_max : float
        Singularity bound: Re p <= sigma_max; singularities in the left half-plane near the
        imaginary axis have |Im p| <= omega_max [rad/s].
    poles : sequence of (p, residue) pairs
        Left-half-plane poles above omega_max in the upper half-plane that the window
        contour's ray passes below; their residue terms 2 Re(r e^{pt}) are added.
    error : bool
        Return (f, error_estimate) instead of f.
    strict : bool
        Raise AccuracyError instead of warning when the estimate exceeds tol * max|f|.

    Returns
    -------
    f (array shaped like t), or (f, err) with ``error=True``.
    """
    t = V.positive("t", t, "s")
    V.positive("tol", tol)
    sigma_max = float(V.real("sigma_max", sigma_max))
    omega_max = float(V.nonnegative("omega_max", omega_max, "rad/s"))
    if not callable(func):
        raise TypeError("func must be callable")
    tf = t.ravel()
    if method == "auto":
        method = "window"
    if method == "window":
        f, e = _window(func, tf, sigma_max, omega_max, poles, level, theta)
    elif method == "talbot":
        f, e = _talbot(func, tf, sigma_max, omega_max, tol, M)
    elif method == "durbin":
        f, e = _durbin(func, tf, sigma_max, tol, N)
    elif method == "qawf":
        f, e = _qawf(func, tf, sigma_max, tol)
    else:
        raise ValueError(f"method must be one of 'auto', 'window', 'talbot', 'durbin', 'qawf' (got {method!r})")
    scale = np.max(np.abs(f)) if f.size else 0.0
    worst = float(np.max(e)) if e.size else 0.0
    if scale > 0 and worst > tol * scale:
        msg = (f"{method}: error estimate {worst:.3g} exceeds tol * max|f| = {tol * scale:.3g}"
               + (" (Talbot cannot enclose singularities near the axis at large omega_max*t; use 'window')"
                  if method == "talbot" else ""))
        if strict:
            raise AccuracyError(msg)
        warnings.warn(msg, AccuracyWarning, stacklevel=2)
    f = f.reshape(t.shape)
    return (f, e.reshape(t.shape)) if error else f


def _window(func, t, sigma_max, omega_max, poles, level, theta):
    level = V.integer("level", level, 1, 3)
    th = 0.0 if theta is None else float(V.in_range("theta", theta, np.pi / 2, np.pi, unit="rad"))
    f = np.zeros_like(t)
    e = np.zeros_like(t)
    order = np.argsort(t)
    ts = t[order]
    fs = np.empty_like(ts)
    es = np.empty_like(ts)
    # windows [tmax/RATIO, tmax] from the largest t downwards
    j = ts.size
    while j > 0:
        tmax = ts[j - 1]
        tmin = tmax / WINDOW_RATIO
        k = np.searchsorted(ts, tmin, side="left")
        sl = slice(k, j)
        vals = []
        for lev in (level, level - 1):
            s, W = _core.window_nodes(tmin, tmax * (1 + 1e-12), sigma_max, omega_max, lev, th)
            A = W * _call(func, s)
            v = _core.expsum(s, A, ts[sl])
            for p, r in poles:
                v = v + 2.0 * np.real(complex(r) * np.exp(complex(p) * ts[sl]))
            vals.append(v)
        fs[sl] = vals[0]
        es[sl] = np.abs(vals[0] - vals[1])
        j = k
    f[order] = fs
    e[order] = es
    return f, e


def _talbot(func, t, sigma_max, omega_max, tol, M):
    if M is None:
        # Abate-Valko: about 0.6 M significant digits, capped by rounding (exp(2M/5) growth)
        M = int(np.clip(np.ceil(-np.log10(tol) / 0.6), 12, 28))
    M = V.integer("M", M, 4, 4096)
    out = []
    for m in (M, max(4, M - 4)):
        s, W = _core.talbot_nodes(t, m, sigma_max, omega_max)
        Fs = _call(func, s.ravel()).reshape(s.shape)
        out.append(np.sum(np.imag(W * Fs), axis=1))
    return out[0], np.abs(out[0] - out[1])


def _durbin(func, t, sigma_max, tol, N):
    # period 2T with T = tmax; the aliasing error is e^{-2 (sigma - sigma_max) T} f(t + 2T),
    # so sigma - sigma_max = ln(10/tol)/(2T); rounding grows like e^{sigma t} <= sqrt(10/tol).
    T = float(np.max(t)) * (1.0 + 1e-9)
    N = 160 if N is None else V.integer("N", N, 8, 20000)
    sigma = sigma_max + np.log(10.0 / tol) / (2.0 * T)
    s = _core.durbin_nodes(sigma, T, N)
    Fs = _call(func, s)
    f, e = _core.durbin_sum(Fs, sigma, T, t)
    f2, _ = _core.durbin_sum(Fs[: N // 2 + 1], sigma, T, t)
    alias = np.exp(-2.0 * (sigma - sigma_max) * T) * np.max(np.abs(f))
    return f, np.maximum(e, np.abs(f - f2)) + alias


def _qawf(func, t, sigma_max, tol):
    sigma = sigma_max + 1.0 / np.max(t)

    def scalar(s):
        return complex(_call(func, np.array([s], complex))[0])

    f = np.empty_like(t)
    e = np.empty_like(t)
    for i, ti in enumerate(t):
        scale = 1.0
        f[i], e[i], ok = _core.qawf(scalar, sigma, ti, max(tol * scale * np.exp(-sigma * ti), 1e-300), 2000)
    return f, e
