"""The phase plane of a relay-jet axis, drawn as the book draws it (book ch. 3, Figs. 3.3-3.14).

    import numpy as np, kosmodyn.phase_plane as pp
    fig = pp.phase_plane(phi, rate, k1=1.0, k2=2.0, sigma_on=1e-3,       # the relay (3.4)
                         accel=0.01, min_on=0.02, save="cycle")           # + the predicted cycle

phi (horizontal) and phi' (vertical) are arrays from any timeseries (a kosmodyn run, a test's own
integration); the relay is given by its gains, sigma = k1 phi + k2 phi' = k1 (phi + tau phi'),
tau = k2/k1, switch-on threshold sigma_on (sigma2) and switch-off sigma_off (sigma1, default =
sigma_on). Drawn:

  * the trajectory;
  * the four switching lines phi' = (-phi +- phi_i)/tau, phi_i = sigma_i/k1 (vertical phi = +-phi_i
    when tau = 0), switch-on solid, switch-off dashed;
  * with accel (eps = M/J) and min_on (Delta t): the predicted symmetric two-sided single-pulse
    cycle with finite pulses, coast lines at +-Delta phi'/2 joined by the parabolic arcs
    1/2 phi'^2 = eps phi + C of the pulses (docs/phase_plane.md), and, dotted, the book's impulsive
    cycle (pulses as jumps at +-phi2);
  * with accel alone: a family of the parabolic arcs of +-eps through the switch-on lines.

The formulas are those of the C++ library (control/phase_plane.hpp); this module does not need the
compiled kosmodyn module (it uses numpy and matplotlib only), so it also draws what a test or a
notebook integrated itself. The figure is built without pyplot (no window, no global state).
Every artist carries a label (gid) naming what it is, so a caller or a test can find it:
"trajectory", "switch-on right", "switch-on left", "switch-off right", "switch-off left",
"predicted cycle", "impulsive cycle", "arc".
"""
from __future__ import annotations

import math
from typing import List, Optional, Sequence, Tuple

import numpy as np
from matplotlib.figure import Figure

__all__ = ["phase_plane", "switching_lines", "finite_pulse_cycle", "save_figure"]

LINE_NAMES = ("switch-on right", "switch-on left", "switch-off right", "switch-off left")


def switching_lines(k1: float, k2: float, sigma_on: float, sigma_off: Optional[float] = None) -> List[Tuple[str, float, float]]:
    """The four switching lines of the relay (3.4) as (name, phi at phi' = 0, tau): the line is
    phi + tau phi' = phi_axis."""
    if not (k1 > 0 and k2 >= 0 and sigma_on > 0):
        raise ValueError(f"phase_plane: need k1 > 0, k2 >= 0, sigma_on > 0, got k1={k1}, k2={k2}, sigma_on={sigma_on}")
    s_off = sigma_on if sigma_off is None else sigma_off
    if not (0 < s_off <= sigma_on):
        raise ValueError(f"phase_plane: sigma_off must be in (0, sigma_on], got {s_off}")
    tau = k2 / k1
    p2, p1 = sigma_on / k1, s_off / k1
    return [(LINE_NAMES[0], p2, tau), (LINE_NAMES[1], -p2, tau), (LINE_NAMES[2], p1, tau), (LINE_NAMES[3], -p1, tau)]


def finite_pulse_cycle(k1: float, k2: float, sigma_on: float, accel: float, min_on: float, delay: float = 0.0,
                       closing_delay: Optional[float] = None, n: int = 40):
    """The symmetric two-sided cycle with finite pulses (docs/phase_plane.md): returns (phi, phi')
    arrays of one closed period and its period T = 8 phi2/dphi' - 4 tau + 4 h0 + 2 p, with the
    torque time p = min_on + h1 - h0 (h0 = delay, h1 = closing_delay, default = delay) and
    dphi' = accel p. No check that the pulse is a single minimum one (the C++ library's
    two_sided_cycle_finite_pulse does that)."""
    tau, p2 = k2 / k1, sigma_on / k1
    h1 = delay if closing_delay is None else closing_delay
    pt = min_on + h1 - delay
    if not pt > 0:
        raise ValueError(f"phase_plane: the pulse's torque time min_on + closing_delay - delay must be > 0, got {pt}")
    dw = accel * pt
    v = 0.5 * dw
    s = np.linspace(0.0, pt, n)
    # right event: on at phi2 - tau v (rate +v), coast h, then -eps for dt: back to the same phi
    on_r = p2 - tau * v + v * delay
    right_phi = on_r + v * s - 0.5 * accel * s * s
    right_w = v - accel * s
    on_l = -on_r
    left_phi = on_l - v * s + 0.5 * accel * s * s
    left_w = -v + accel * s
    phi = np.concatenate([[on_l], [p2 - tau * v], right_phi, [-p2 + tau * v], left_phi])
    w = np.concatenate([[v], [v], right_w, [-v], left_w])
    period = 8.0 * p2 / dw - 4.0 * tau + 4.0 * delay + 2.0 * pt
    return phi, w, period


def save_figure(fig: Figure, stem: str, formats: Sequence[str] = ("png", "svg"), dpi: int = 150) -> List[str]:
    """Writes STEM.png and STEM.svg (or the given formats); returns the paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    paths = []
    for f in formats:
        p = f"{stem}.{f}"
        fig.savefig(p, dpi=dpi, format=f)
        paths.append(p)
    return paths


def phase_plane(phi, rate, k1: float, k2: float, sigma_on: float, sigma_off: Optional[float] = None,
                accel: Optional[float] = None, min_on: Optional[float] = None, delay: float = 0.0,
                closing_delay: Optional[float] = None, angle_unit: str = "rad", title: Optional[str] = None, save: Optional[str] = None,
                formats: Sequence[str] = ("png", "svg")) -> Figure:
    """The phase plane (phi horizontal, phi' vertical) of a trajectory with the relay's switching
    lines and, given accel (and min_on), the parabolic arcs and the predicted limit cycle.

    phi, rate: arrays [rad, rad/s]; k1, k2, sigma_on, sigma_off: the relay (3.4); accel: eps = M/J
    [rad/s^2]; min_on: the minimum on-time [s]; delay: the switching (opening) delay h0 [s];
    closing_delay: h1 [s] (default: = delay). angle_unit
    "rad" or "deg" scales the axes only (the inputs stay SI). Returns the Figure; save="STEM" also
    writes STEM.png and STEM.svg.
    """
    phi = np.asarray(phi, dtype=float)
    rate = np.asarray(rate, dtype=float)
    if phi.shape != rate.shape or phi.ndim != 1 or phi.size < 2:
        raise ValueError(f"phase_plane: phi and rate must be 1-D arrays of the same length >= 2, got {phi.shape} and {rate.shape}")
    if angle_unit not in ("rad", "deg"):
        raise ValueError(f"phase_plane: angle_unit must be 'rad' or 'deg', got {angle_unit!r}")
    k = 180.0 / math.pi if angle_unit == "deg" else 1.0
    lines = switching_lines(k1, k2, sigma_on, sigma_off)

    fig = Figure(figsize=(7.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(phi * k, rate * k, color="C0", lw=1.0, label="trajectory", gid="trajectory")

    # the extent: the trajectory and the dead zone, with a margin
    p2 = sigma_on / k1
    xmax = max(float(np.max(np.abs(phi))), 1.5 * p2) * 1.1
    ymax = max(float(np.max(np.abs(rate))), 1e-300) * 1.2
    if accel is not None and min_on is not None:
        ymax = max(ymax, 0.6 * accel * min_on * 1.2)

    for name, phi_axis, tau in lines:
        style = "-" if name.startswith("switch-on") else "--"
        if tau == 0.0:
            xs, ys = np.array([phi_axis, phi_axis]), np.array([-ymax, ymax])
        else:
            xs = np.array([-xmax, xmax])
            ys = (phi_axis - xs) / tau  # phi + tau phi' = phi_axis
        ax.plot(xs * k, ys * k, style, color="C3" if name.endswith("right") else "C2", lw=1.0, label=name, gid=name)

    if accel is not None:
        if not (accel > 0):
            raise ValueError(f"phase_plane: accel must be > 0, got {accel}")
        if min_on is not None:
            if not (min_on > 0):
                raise ValueError(f"phase_plane: min_on must be > 0, got {min_on}")
            cphi, cw, period = finite_pulse_cycle(k1, k2, sigma_on, accel, min_on, delay, closing_delay)
            v = 0.5 * (cw.max() - cw.min())
            ax.plot(cphi * k, cw * k, color="k", lw=1.6, label=f"predicted cycle (T = {period:.4g} s)", gid="predicted cycle")
            ax.plot(np.array([-p2, p2, p2, -p2, -p2]) * k, np.array([v, v, -v, -v, v]) * k, ":", color="0.4", lw=1.0,
                    label=f"impulsive cycle (T = {8 * p2 / (2 * v):.4g} s)", gid="impulsive cycle")
        else:
            # a family of parabolas 1/2 y^2 = eps x + C of -eps (right line) and +eps (left line)
            tau = k2 / k1
            for y0 in np.linspace(0.2, 1.0, 4) * ymax:
                for side in (+1, -1):
                    x0 = side * p2 - tau * side * y0
                    ys = np.linspace(-y0, y0, 60) * side
                    xs = x0 + side * (y0 * y0 - ys * ys) / (2 * accel)  # vertex beyond the line
                    ax.plot(xs * k, ys * k, color="0.6", lw=0.6, gid="arc")

    ax.axhline(0.0, color="0.7", lw=0.5)
    ax.axvline(0.0, color="0.7", lw=0.5)
    ax.set_xlim(-xmax * k, xmax * k)
    ax.set_ylim(-ymax * k, ymax * k)
    ax.set_xlabel(rf"$\varphi$ [{angle_unit}]")
    ax.set_ylabel(rf"$\dot\varphi$ [{angle_unit}/s]")
    if title:
        ax.set_title(title)
    ax.legend(loc="upper right", fontsize=7)
    ax.grid(True, lw=0.3)
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.tight_layout()
    if save:
        save_figure(fig, save, formats)
    return fig
