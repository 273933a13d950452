"""Matplotlib figures: one function per figure of the paper, and helpers for users.

matplotlib is imported lazily (``pip install wrcontact[plot]``).  Without a
display (and without a backend chosen by the user, e.g. the notebook's inline
backend) the Agg backend is selected, so the functions work on headless
machines.  Every ``figN()`` returns a ``matplotlib.figure.Figure``; the data
come from ``wrcontact.paper`` so the CLI and the notebooks draw the same
numbers.

Units on the axes: time in ms for the short windows and s for the long ones,
forces in kN, displacements in mm.  The contact force is the dynamic part,
compression positive (F = k_H (z + w0 - u), eq 36).
"""
from __future__ import annotations

import math
import os
import sys

import numpy as np

__all__ = ["fig8", "fig9", "fig11", "fig13", "fig15", "fig16", "fig17", "fig18", "FIGURES",
           "plot_history", "plot_sweep", "plot_heatmap", "save_all"]

_COLORS = {"F": "#1f4e9c", "u": "#b2182b", "w0": "#1b7837", "re": "#1f4e9c", "im": "#d95f02",
           "mark": "0.35"}


def _plt():
    """pyplot, with the Agg backend chosen when there is no display and no explicit choice."""
    import matplotlib

    if "matplotlib.pyplot" not in sys.modules and not os.environ.get("MPLBACKEND"):
        headless = sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                             or os.environ.get("WAYLAND_DISPLAY"))
        if headless:
            matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _style(ax):
    ax.grid(True, which="major", color="0.85", lw=0.6)
    ax.minorticks_on()
    ax.grid(True, which="minor", color="0.93", lw=0.4)
    ax.tick_params(direction="in", which="both", top=True, right=True)
    ax.set_axisbelow(True)


def _new(nrows=1, ncols=1, figsize=(7.0, 4.2), **kw):
    plt = _plt()
    fig, axes = plt.subplots(nrows, ncols, figsize=figsize, constrained_layout=True, squeeze=False, **kw)
    for ax in axes.flat:
        _style(ax)
    return fig, axes


def _caption(fig, text, width=130):
    import textwrap

    fig.text(0.5, -0.01, "\n".join(textwrap.wrap(text, width)), ha="center", va="top", fontsize=8,
             color="0.25")


def _note(ax, text, loc="lower right"):
    x = 0.98 if "right" in loc else 0.02
    y = 0.04 if "lower" in loc else 0.96
    ax.annotate(text, xy=(x, y), xycoords="axes fraction", ha="right" if "right" in loc else "left",
                va="bottom" if "lower" in loc else "top", fontsize=8,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.7", lw=0.5, alpha=0.92))


def _vmark(ax, x, label, y=0.97, scale=1.0):
    ax.axvline(x * scale, color=_COLORS["mark"], lw=0.9, ls="--")
    ax.annotate(label, xy=(x * scale, y), xycoords=("data", "axes fraction"), xytext=(3, 0),
                textcoords="offset points", ha="left", va="top", fontsize=8, color="0.2")


# ------------------------------------------------------------------ Fig. 8
def fig8(data=None):
    """Fig. 8: xi(gamma) = 1 - 2 sin(gamma/2)/sin(2 gamma), eq 24, for 0 < gamma < pi/2."""
    from . import paper

    d = paper.fig8_data() if data is None else data
    fig, ax = _new()
    ax = ax[0, 0]
    ax.plot(d["gamma"], d["xi"], color=_COLORS["F"], lw=1.6, label=r"$\xi(\gamma)$")
    ax.axhline(0.5, color=_COLORS["im"], lw=1.0, ls=":", label=r"small-angle limit $\xi \to 1/2$")
    ax.set_xlim(0, np.pi / 2)
    ax.set_ylim(-10, 1)
    ax.set_xticks([0, np.pi / 8, np.pi / 4, 3 * np.pi / 8, np.pi / 2])
    ax.set_xticklabels(["0", r"$\pi/8$", r"$\pi/4$", r"$3\pi/8$", r"$\pi/2$"])
    ax.set_xlabel(r"relative angle $\gamma$ [rad]")
    ax.set_ylabel(r"$\xi$ [-]")
    ax.set_title(r"Fig. 8: $\xi = 1 - 2\,\sin(\gamma/2)/\sin(2\gamma)$ (eq 24); "
                 r"$\xi \to -\infty$ as $\gamma \to \pi/2$", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    return fig


# ------------------------------------------------------------------ Fig. 9
def fig9(data=None):
    """Fig. 9: piecewise-linear spring-base displacement z(t) of eq 27 (gamma = 18 deg,
    R = 0.4 m, u1 = 0.04 m, v = 80 km/h)."""
    from . import paper

    d = paper.fig9_data() if data is None else data
    fig, ax = _new()
    ax = ax[0, 0]
    ms = 1e3
    ax.plot(d["t"] * ms, d["z"] * 1e3, color=_COLORS["F"], lw=1.6, label="z(t), eq 27")
    _vmark(ax, d["tC"], r"$t_C$ = %.2f ms" % (d["tC"] * ms), y=0.3, scale=ms)
    _vmark(ax, d["tB"], r"$t_B$ = %.2f ms" % (d["tB"] * ms), y=0.15, scale=ms)
    ax.axhline(d["u1"] * 1e3, color=_COLORS["im"], lw=0.9, ls=":", label=r"$u_1$ = %.0f mm" % (d["u1"] * 1e3))
    g = d["params"]
    ax.set_xlim(0, d["t"][-1] * ms)
    ax.set_ylim(0, 1.1 * d["u1"] * 1e3)
    ax.set_xlabel("time t [ms]")
    ax.set_ylabel("spring-base displacement z [mm]")
    ax.set_title("Fig. 9: z(t) for a kink, eq 27 (small-angle form)\n"
                 r"$\gamma$ = %.0f°, R = %.1f m, $u_1$ = %.2f m, v = %.0f km/h; initial wheel velocity "
                 r"$\gamma v$ = %.2f m/s (eq 26)"
                 % (math.degrees(g["gamma"]), g["R"], g["u1"], g["v"] * 3.6, d["v0"]), fontsize=10)
    ax.legend(loc="lower right", fontsize=8)
    return fig


# ----------------------------------------------------------------- Fig. 11
def fig11(data=None):
    """Fig. 11: rigid track, wheel passing a step: impact (double-point contact, eq 28) vs
    spring-base step (single-point contact, eq 31): u, u' and F."""
    from . import paper

    d = paper.fig11_data() if data is None else data
    fig, axes = _new(3, 2, figsize=(8.5, 7.0), sharex=True)
    t = d["t"] * 1e3
    cases = [("impact", "double-point contact: impact, eq 28\n"
              r"$u(0)=0,\ \dot u(0)=v_0$ = %.3f m/s (eq 2)" % d["v0"]),
             ("step", "single-point contact: spring-base step, eq 31\n"
              r"$z = u_0 H(t)$, $u_0$ = %.0f mm" % (d["u0"] * 1e3))]
    rows = [("u", 1e3, "wheel displacement u [mm]", _COLORS["u"]),
            ("u_dot", 1.0, "wheel velocity u' [m/s]", _COLORS["w0"]),
            ("F", 1e-3, "contact force F [kN]", _COLORS["F"])]
    for j, (key, title) in enumerate(cases):
        for i, (q, sc, lab, col) in enumerate(rows):
            ax = axes[i, j]
            ax.plot(t, d[key][q] * sc, color=col, lw=1.4)
            ax.axhline(0, color="0.4", lw=0.6)
            if j == 0:
                ax.set_ylabel(lab)
        axes[0, j].set_title(title, fontsize=9)
        axes[-1, j].set_xlabel("time t [ms]")
    a = d["amplitudes"]
    axes[2, 0].axhline(-a["F_impact"] * 1e-3, color=_COLORS["mark"], ls="--", lw=0.8)
    _note(axes[0, 0], r"$\hat u = v\sqrt{2 m_w u_0/(k_H R)}$ = %.2f mm (eq 29)" % (a["u_impact"] * 1e3),
          "upper right")
    _note(axes[2, 0], r"$\hat F = v\sqrt{2 u_0 k_H m_w/R}$ = %.0f kN (eq 30)" % (a["F_impact"] * 1e-3),
          "upper right")
    _note(axes[0, 1], r"$\hat u = 2u_0$ (eq 32)", "upper right")
    _note(axes[2, 1], r"$\hat F = k_H u_0$ = %.0f kN (eq 33 prints $2k_Hu_0$)" % (a["F_step"] * 1e-3),
          "upper right")
    for ax in axes[[0, 2], :].flat:
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.35 * (hi - lo))
    axes[0, 0].set_xlim(t[0], t[-1])
    fig.suptitle("Fig. 11: wheel on a Hertz spring on rigid track passing a step "
                 r"($v$ = %.1f m/s, $u_0$ = %.0f mm, $k_H$ = %.4g$\cdot10^9$ N/m, $m_w$ = %.0f kg)"
                 % (d["speed"], d["u0"] * 1e3, d["kH"] / 1e9, d["mass"]), fontsize=10)
    _caption(fig, "Sign convention: F is compression positive, F = k_H (z - u). After the upward impact the "
             "spring is stretched (u > z = 0), so F starts negative and is in antiphase with u; the paper "
             "draws it in phase with u (tension positive). The impact itself (infinite force, zero duration) "
             "is the initial condition and is not drawn.", width=120)
    return fig


# ----------------------------------------------------------------- Fig. 13
def fig13(data=None):
    """Fig. 13: Re and Im of Z(s) (eq 50) vs omega, s = 0.1 + i omega, Fig. 9's parameters."""
    from . import paper

    d = paper.fig13_data() if data is None else data
    fig, axes = _new(1, 2, figsize=(10.0, 4.2), gridspec_kw={"width_ratios": [1, 1.6]})
    for ax, om, Z, ttl in ((axes[0, 0], d["omega_zoom"], d["Z_zoom"], "near the peak (width $\\sigma$)"),
                           (axes[0, 1], d["omega"], d["Z"], "decay with $|\\omega|$ (vertical zoom)")):
        ax.plot(om, Z.real, color=_COLORS["re"], lw=1.4, label=r"Re $\tilde z(s)$ (symmetric)")
        ax.plot(om, Z.imag, color=_COLORS["im"], lw=1.4, label=r"Im $\tilde z(s)$ (antisymmetric)")
        ax.axhline(0, color="0.4", lw=0.6)
        ax.set_xlim(om[0], om[-1])
        ax.set_xlabel(r"angular frequency $\omega$ [rad/s]")
        ax.set_ylabel(r"$\tilde z(s)$ [m s]")
        ax.set_title(ttl, fontsize=9)
    lim = 4 * np.max(np.abs(d["Z"][np.abs(d["omega"]) > 0.1 * d["omega"][-1]]))
    axes[0, 1].set_ylim(-lim, lim)
    axes[0, 0].legend(loc="upper left", fontsize=8)
    g = d["params"]
    fig.suptitle("Fig. 13: transformed kink excitation $\\tilde z(s)$, eq 50, "
                 r"$s = \sigma + i\omega$, $\sigma$ = %g 1/s; " % d["sigma"] +
                 r"parameters of Fig. 9 ($\gamma$ = %.0f°, R = %.1f m, $u_1$ = %.2f m, v = %.0f km/h)"
                 % (math.degrees(g["gamma"]), g["R"], g["u1"], g["v"] * 3.6), fontsize=10)
    _caption(fig, "The paper says 'the same parameter values as have been used in Figure 8': Fig. 8 has no "
             "such parameters, Fig. 9's are meant (erratum). Near s = 0, z(s) ~ u1/s: "
             "Re = u1 sigma/(sigma^2 + omega^2), peak u1/sigma = %.2f m s." % (g["u1"] / d["sigma"]))
    return fig


# ------------------------------------------------------------ Figs. 15-17
def _two_windows(d, title, marks, caption=None):
    fig, axes = _new(1, 2, figsize=(10.0, 4.0))
    for ax, key, sc, unit in ((axes[0, 0], "short", 1e3, "ms"), (axes[0, 1], "long", 1.0, "s")):
        h = d[key]
        ax.plot(h.t * sc, h.F * 1e-3, color=_COLORS["F"], lw=1.1 if key == "long" else 1.4)
        ax.axhline(0, color="0.4", lw=0.6)
        ax.set_xlim(h.t[0] * sc, h.t[-1] * sc)
        ax.set_xlabel(f"time t [{unit}]")
        ax.set_ylabel("contact force F [kN]")
        for x, lab in marks:
            if h.t[0] <= x <= h.t[-1] and (key == "short" or x > 0.02 * h.t[-1]):
                _vmark(ax, x, lab, scale=sc)
    axes[0, 0].set_title("short time", fontsize=9)
    axes[0, 1].set_title("longer time (trapped mode)", fontsize=9)
    fig.suptitle(title, fontsize=10)
    if caption:
        _caption(fig, caption)
    return fig


_SIGN = ("F: dynamic contact force (static load 112.5 kN excluded), compression positive, "
         "F = k_H (z + w0 - u) (eq 36), by numerical inversion of eq 48.")


def fig15(data=None):
    """Fig. 15: step u0 = 1 mm, double-point contact (impact): F(t) on [0, 10 ms] and [0, 0.2 s]."""
    from . import paper

    d = paper.fig15_data() if data is None else data
    fmin = float(np.min(d["long"].F))
    return _two_windows(
        d, "Fig. 15: contact force after the impact at a step ($u_0$ = 1 mm, v = 22.2 m/s, "
        r"$v_0$ = %.3f m/s, eq 2); excitation eq 8 ends at $t_B$ (eq 7)" % d["v0"],
        [(d["tB"], r"$t_B$ = %.2f ms" % (d["tB"] * 1e3))],
        _SIGN + f" Minimum {fmin / 1e3:.1f} kN: the linear model loses contact (the paper: 'negative "
        "contact forces larger than 500 kN').")


def fig16(data=None):
    """Fig. 16: step u0 = 1 mm, continuous single-point contact (v0 = 0), same windows."""
    from . import paper

    d = paper.fig16_data() if data is None else data
    return _two_windows(
        d, "Fig. 16: contact force for the step ($u_0$ = 1 mm, v = 22.2 m/s) assuming continuous "
        r"single-point contact ($v_0$ = 0); excitation eq 8",
        [(d["tB"], r"$t_B$ = %.2f ms" % (d["tB"] * 1e3))], _SIGN)


def fig17(data=None):
    """Fig. 17: kink gamma = 0.01 rad, u1 = 2.5 mm (small-angle eqs 26-27), with impact; t_C marked."""
    from . import paper

    d = paper.fig17_data() if data is None else data
    return _two_windows(
        d, r"Fig. 17: contact force after the impact at a kink ($\gamma$ = 0.01 rad, $u_1$ = 2.5 mm, "
        r"v = 22.2 m/s, $v_0 = \gamma v$, eqs 26-27); excitation ramp ends at $t_C$",
        [(d["tC"], r"$t_C$ = %.2f ms" % (d["tC"] * 1e3))],
        _SIGN + " The slope of F changes at t_C, where the spring-base rate halves (eq 27); the short "
        "window is 20 ms here so that t_C = 11.2 ms is inside it.")


# ----------------------------------------------------------------- Fig. 18
def fig18(data=None):
    """Fig. 18: Im k1..k4 (Appendix A, eqs 55-57) vs omega for small sigma > 0."""
    from . import paper

    d = paper.fig18_data() if data is None else data
    fig, ax = _new(figsize=(7.5, 4.5))
    ax = ax[0, 0]
    styles = {"k1": ("#1f4e9c", "-"), "k2": ("#b2182b", "-"), "k3": ("#d95f02", "--"), "k4": ("#1b7837", "--")}
    for name, k in d["k"].items():
        c, ls = styles[name]
        half = "upper" if name in ("k1", "k4") else "lower"
        ax.plot(d["omega"], k.imag, color=c, ls=ls, lw=1.5, label=r"Im $k_%s$ (%s half-plane)" % (name[1], half))
    ax.axhline(0, color="0.4", lw=0.6)
    for x in (-d["omega_c"], d["omega_c"]):
        ax.axvline(x, color=_COLORS["mark"], ls=":", lw=0.9)
    ax.annotate(r"$\pm\omega_c$ = %.0f rad/s" % d["omega_c"], xy=(d["omega_c"], 0.97), xycoords=("data", "axes fraction"),
                xytext=(4, 0), textcoords="offset points", va="top", fontsize=8)
    ax.set_xlim(d["omega"][0], d["omega"][-1])
    ax.set_xlabel(r"angular frequency $\omega$ [rad/s]")
    ax.set_ylabel(r"Im $k$ [1/m]")
    ax.set_title("Fig. 18: imaginary parts of the poles $k_{1..4} = (\\pm1 \\pm i)\\,k_0$ of integrand (42), "
                 "eqs 55-57\n" r"$k_0 = q(s)^{1/4}/\sqrt{2}$, $s = \sigma + i\omega$, $\sigma$ = %g 1/s "
                 r"(plain $s^2$: erratum of eq 55 corrected)" % d["sigma"], fontsize=9)
    ax.legend(loc="center right", fontsize=8, ncols=2)
    return fig


FIGURES = {"fig08": fig8, "fig09": fig9, "fig11": fig11, "fig13": fig13, "fig15": fig15, "fig16": fig16,
           "fig17": fig17, "fig18": fig18}


def save_all(out, dpi=150, progress=None):
    """Write every paper figure as out/figNN.png; returns the list of paths.

    ``progress(name, index, total)`` is called before each figure."""
    plt = _plt()
    os.makedirs(out, exist_ok=True)
    paths = []
    for i, (name, f) in enumerate(FIGURES.items()):
        if progress is not None:
            progress(name, i + 1, len(FIGURES))
        fig = f()
        p = os.path.join(out, name + ".png")
        fig.savefig(p, dpi=dpi, bbox_inches="tight")
        plt.close(fig)
        paths.append(p)
    return paths


# ------------------------------------------------------------ user helpers
def plot_history(h, index=None, quantities=("F", "u", "w0"), time_unit="s", label=None, fig=None):
    """Plot a ``History`` (from ``contact_force``): F [kN], u [mm], w0 [mm] against t.

    For a sweep (F of shape params + t.shape), ``index`` selects one parameter set
    (a tuple); with ``index=None`` every history is drawn (at most 20).  Quantities that
    were not computed are skipped.  Pass ``fig`` (from an earlier call) to overlay.
    Returns the Figure.
    """
    qs = [q for q in quantities if getattr(h, q, None) is not None]
    if not qs:
        raise ValueError("the History holds none of the requested quantities")
    meta = {"F": (1e-3, "contact force F [kN]"), "u": (1e3, "wheel displacement u [mm]"),
            "u_dot": (1.0, "wheel velocity u' [m/s]"), "w0": (1e3, "rail displacement w0 [mm]"),
            "w0_dot": (1.0, "rail velocity w0' [m/s]")}
    tsc = {"s": 1.0, "ms": 1e3}[time_unit]
    t = np.asarray(h.t).ravel()
    if fig is None:
        fig, axes = _new(len(qs), 1, figsize=(7.5, 1.0 + 2.1 * len(qs)), sharex=True)
        axes = axes[:, 0]
    else:
        axes = fig.axes
    for ax, q in zip(axes, qs):
        y = np.asarray(getattr(h, q))
        if index is not None:
            y = y[index]
        y = y.reshape(-1, t.size)
        if y.shape[0] > 20:
            raise ValueError(f"{y.shape[0]} histories: pass index= to choose one")
        sc, lab = meta[q]
        for k, yk in enumerate(y):
            ax.plot(t * tsc, yk * sc, lw=1.2, label=label if k == 0 else None)
        ax.axhline(0, color="0.4", lw=0.6)
        ax.set_ylabel(lab)
    axes[-1].set_xlabel(f"time t [{time_unit}]")
    axes[0].set_xlim(t.min() * tsc, t.max() * tsc)
    if fig._suptitle is None:
        fig.suptitle(f"{h.contact}-point contact; F compression positive, static load excluded", fontsize=10)
    if any(line.get_label() and not line.get_label().startswith("_") for line in axes[0].get_lines()):
        axes[0].legend(fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=3, frameon=False)
    return fig


def _plain_log(axis):
    """Log axis with plain-number tick labels (0.2, 0.5, 1, 2, 5, ...)."""
    from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    fmt = ScalarFormatter()
    fmt.set_scientific(False)
    axis.set_major_formatter(fmt)
    axis.set_minor_formatter(NullFormatter())


def _axes(ax, xlabel, ylabel, title, logx, logy):
    """Log scales with plain tick labels, axis labels and the title of a study plot."""
    if logx:
        ax.set_xscale("log")
        _plain_log(ax.xaxis)
    if logy:
        ax.set_yscale("log")
        _plain_log(ax.yaxis)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)


def plot_sweep(x, curves, xlabel, ylabel, title=None, ax=None, logx=False, logy=False, scale=1.0, styles=None):
    """Parameter-study curves: ``curves`` maps a label to y values over x.

    ``scale`` multiplies y (e.g. 1e-3 for kN); ``styles`` maps a label to plot keywords;
    ``logx``/``logy`` use log axes with plain tick labels.  Returns the Figure."""
    if ax is None:
        fig, ax = _new(figsize=(7.0, 4.2))
        ax = ax[0, 0]
    else:
        fig = ax.figure
        _style(ax)
    for i, (lab, y) in enumerate(curves.items()):
        kw = (styles or {}).get(lab, {})
        ax.plot(x, np.asarray(y) * scale, lw=1.4, label=lab, **kw)
    _axes(ax, xlabel, ylabel, title, logx, logy)
    ax.legend(fontsize=8)
    return fig


def plot_heatmap(x, y, values, xlabel, ylabel, clabel, title=None, ax=None, scale=1.0, cmap="viridis",
                 contours=None, logy=False):
    """Heat map of values[len(y), len(x)] * scale on the (x, y) grid (cell centres), with
    optional contour levels and a log y axis.  Returns the Figure."""
    if ax is None:
        fig, ax = _new(figsize=(7.0, 4.8))
        ax = ax[0, 0]
    else:
        fig = ax.figure
    V = np.asarray(values) * scale
    m = ax.pcolormesh(x, y, V, shading="auto", cmap=cmap)
    cb = fig.colorbar(m, ax=ax)
    cb.set_label(clabel)
    if contours is not None:
        cs = ax.contour(x, y, V, levels=contours, colors="w", linewidths=0.8)
        ax.clabel(cs, fontsize=7, fmt="%g")
    _axes(ax, xlabel, ylabel, title, False, logy)
    return fig
