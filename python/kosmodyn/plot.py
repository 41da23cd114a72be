"""Plots of kosmodyn runs (matplotlib), including the panels of the tether paper's figures.

    import kosmodyn, kosmodyn.plot as kp
    run = kosmodyn.Scenario.from_file("scenarios/paper/fig3_nominal.yaml").run()
    kp.fig3(run, save="fig3")                  # writes fig3.png and fig3.svg
    kp.signals(run, ["l", "F_c"], save="lf")    # any signals, one panel each

Every function returns the matplotlib Figure and, with save="STEM", writes STEM.png and
STEM.svg (formats= changes that). The figures are built without pyplot, so nothing opens a
window and no global state changes; pass the Figure to a notebook's display() to show it.

Paper figures (Zabolotnov et al. 2022, digest in shared/reference/paper.md):
  fig3  planar deployment (kind tether_planar): l, l_dot, angular rates, tension F_c; with a
        second run of the same program without hub control (k_theta = 0) also panels d, e:
        its angular rates and tension.
  fig5  spatial formation (kind tether_spatial): tether lengths, speeds, tensions and spin rates
        (solid: the run, dashed: the nominal program), satellite trajectories about the system
        centre of mass, the angle alpha_c1.
  fig6  spatial formation with rigid satellites: hub and satellite-1 rates, the angles
        alpha_c (hub vs tethers) and alpha_1 (satellite 1 vs its tether), the hub control
        torque M_theta and the satellite-1 damping torque M_z.
The paper's panels are described in prose only (no plotted numbers are given), so the
quantities per panel follow the digest's reading of the text.
"""
from __future__ import annotations

import math
from typing import Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np
from matplotlib.figure import Figure

__all__ = ["signals", "fig3", "fig5", "fig6", "save_figure"]

# Readable labels of the paper's quantities (math text), by signal name.
_LABELS: Dict[str, str] = {
    "l": r"$l$",
    "l_dot": r"$\dot l$",
    "theta_dot": r"$\dot\theta$ (hub)",
    "theta_t_dot": r"$\dot\theta_t$ (tethers)",
    "F_c": r"$F_c$",
    "M_theta": r"$M_\theta$",
}


def _need(run, names: Iterable[str], what: str) -> None:
    missing = [n for n in names if n not in run.series]
    if missing:
        raise KeyError(
            f"{what} needs the signals {', '.join(missing)}, which this run does not have "
            f"(kind {run.summary.get('scenario', {}).get('kind', '?')}; signals: {', '.join(run.series)})"
        )


def _unit(run, name: str) -> str:
    u = run.units.get(name, "")
    return "" if u in ("", "1", "-") else f" [{u}]"


def save_figure(fig: Figure, stem: str, formats: Sequence[str] = ("png", "svg"), dpi: int = 150) -> List[str]:
    """Writes fig as STEM.png and STEM.svg (or the given formats); returns the paths."""
    paths = []
    for fmt in formats:
        path = f"{stem}.{fmt}"
        # No bbox_inches="tight": the constrained layout already fits, and tight doubles the drawing.
        fig.savefig(path, format=fmt, dpi=dpi)
        paths.append(path)
    return paths


def _finish(fig: Figure, save: Optional[str], formats: Sequence[str]) -> Figure:
    if save:
        save_figure(fig, save, formats)
    return fig


def _grid(n: int, ncols: int, width: float = 5.0, height: float = 3.2) -> Tuple[Figure, list]:
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(width * ncols, height * nrows), layout="constrained")
    axes = [fig.add_subplot(nrows, ncols, i + 1) for i in range(n)]
    return fig, axes


def _panel_letter(ax, letter: str) -> None:
    ax.set_title(f"({letter})", loc="left", fontsize=10, fontweight="bold")


def signals(
    run,
    names: Sequence[Union[str, Sequence[str]]],
    save: Optional[str] = None,
    formats: Sequence[str] = ("png", "svg"),
    ncols: int = 1,
    title: Optional[str] = None,
    t_range: Optional[Tuple[float, float]] = None,
) -> Figure:
    """One panel per entry of `names`; an entry that is a list overlays those signals.

    Example: signals(run, ["l", ["theta_dot", "theta_t_dot"], "F_c"]).
    """
    groups = [[n] if isinstance(n, str) else list(n) for n in names]
    _need(run, [n for g in groups for n in g], "kosmodyn.plot.signals")
    fig, axes = _grid(len(groups), ncols, width=7.0 if ncols == 1 else 5.0, height=2.6)
    t = run.time
    for ax, g in zip(axes, groups):
        for n in g:
            ax.plot(t, run[n], label=f"{n}{_unit(run, n)}", lw=1.2)
        units = {run.units.get(n, "") for n in g}
        ax.set_ylabel(run.label(g[0]) if len(g) == 1 else (f"[{units.pop()}]" if len(units) == 1 else ""))
        if len(g) > 1:
            ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        if t_range:
            ax.set_xlim(*t_range)
    for ax in axes:
        ax.set_xlabel("t [s]")
    fig.suptitle(title or run.summary.get("scenario", {}).get("name", ""))
    return _finish(fig, save, formats)


def _events(ax, run, names=("t1", "t2", "t_end")) -> None:
    """Thin vertical lines at the deployment phase changes (events whose name ends in one of names)."""
    for e in run.events:
        if any(e["name"].endswith(n) for n in names):
            ax.axvline(e["t_s"], color="0.6", lw=0.6, ls=":")


def fig3(run, run_no_hub_control=None, save: Optional[str] = None, formats: Sequence[str] = ("png", "svg")) -> Figure:
    """Paper Fig. 3: the planar nominal deployment (kind tether_planar).

    (a) tether length l, (b) deployment speed l_dot, (c) angular rates theta_dot (hub) and
    theta_t_dot (tethers), (d) tension F_c. With `run_no_hub_control` (the same program with
    k_theta = 0, paper Fig. 3d-3e) also (e) its angular rates and (f) its tension over the
    tension of the controlled run (dashed).
    """
    need = ["l", "l_dot", "theta_dot", "theta_t_dot", "F_c"]
    _need(run, need, "kosmodyn.plot.fig3")
    if run_no_hub_control is not None:
        _need(run_no_hub_control, need, "kosmodyn.plot.fig3 (run without hub control)")
    n = 4 if run_no_hub_control is None else 6
    fig, axes = _grid(n, 2, width=5.6, height=3.0)
    t = run.time
    a, b, c, d = axes[:4]
    a.plot(t, run["l"], color="C0")
    a.set_ylabel("l" + _unit(run, "l"))
    b.plot(t, run["l_dot"], color="C0")
    b.set_ylabel(r"$\dot l$" + _unit(run, "l_dot"))
    c.plot(t, run["theta_dot"], color="C1", label=_LABELS["theta_dot"])
    c.plot(t, run["theta_t_dot"], color="C0", ls="--", label=_LABELS["theta_t_dot"])
    c.set_ylabel("angular rate" + _unit(run, "theta_dot"))
    c.legend(fontsize=8)
    d.plot(t, run["F_c"], color="C3")
    d.set_ylabel(r"$F_c$" + _unit(run, "F_c"))
    for ax, letter in zip(axes[:4], "abcd"):
        _panel_letter(ax, letter)
        _events(ax, run)
    if run_no_hub_control is not None:
        r0 = run_no_hub_control
        e, f = axes[4:]
        e.plot(r0.time, r0["theta_dot"], color="C1", label=_LABELS["theta_dot"] + r", $k_\theta=0$")
        e.plot(r0.time, r0["theta_t_dot"], color="C0", ls="--", label=_LABELS["theta_t_dot"] + r", $k_\theta=0$")
        e.set_ylabel("angular rate" + _unit(r0, "theta_dot"))
        e.legend(fontsize=8)
        f.plot(r0.time, r0["F_c"], color="C3", label=r"$F_c$, $k_\theta=0$")
        f.plot(t, run["F_c"], color="0.3", ls="--", lw=0.9, label=r"$F_c$, $k_\theta\neq0$")
        f.set_ylabel(r"$F_c$" + _unit(r0, "F_c"))
        f.legend(fontsize=8)
        for ax, letter in zip((e, f), "ef"):
            _panel_letter(ax, letter)
            _events(ax, r0)
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
    fig.suptitle("Planar deployment (paper Fig. 3): " + run.summary.get("scenario", {}).get("name", ""))
    return _finish(fig, save, formats)


def _indices(run, prefix: str, suffix: str) -> List[int]:
    """k = 1, 2, ... for which PREFIXk.SUFFIX is a signal."""
    out = []
    k = 1
    while f"{prefix}{k}.{suffix}" in run.series:
        out.append(k)
        k += 1
    return out


def fig5(run, save: Optional[str] = None, formats: Sequence[str] = ("png", "svg")) -> Figure:
    """Paper Fig. 5: the spatial formation (kind tether_spatial), point-mass satellites.

    (a) tether lengths L_k, (b) deployment speeds L_dot_k, (c) tensions, (d) spin rates (solid:
    this run; dashed: the nominal program), (e) satellite trajectories about the system centre
    of mass in the formation plane, (f) the angle alpha_c1 between the hub axis and tether 1.
    """
    ks = _indices(run, "tether", "L")
    if not ks:
        raise KeyError("kosmodyn.plot.fig5 needs tether1.L, tether2.L, ... (a tether_spatial run); "
                       f"signals: {', '.join(run.series)}")
    need = ["nominal.l", "nominal.l_dot", "nominal.tension", "nominal.spin_rate", "formation.spin_rate", "hub.spin_rate"]
    need += [f"tether{k}.{q}" for k in ks for q in ("L_dot", "tension", "alpha_c")]
    need += [f"sat{k}.{q}" for k in ks for q in ("x_cm", "y_cm")]
    _need(run, need, "kosmodyn.plot.fig5")
    fig, axes = _grid(6, 2, width=5.6, height=3.1)
    t = run.time
    a, b, c, d, e, f = axes
    for k in ks:
        a.plot(t, run[f"tether{k}.L"], lw=1.1, label=f"$L_{k}$")
        b.plot(t, run[f"tether{k}.L_dot"], lw=1.1, label=rf"$\dot L_{k}$")
        c.plot(t, run[f"tether{k}.tension"], lw=0.9, label=f"$T_{k}$")
    a.plot(t, run["nominal.l"], "k--", lw=1.0, label="nominal")
    b.plot(t, run["nominal.l_dot"], "k--", lw=1.0, label="nominal")
    c.plot(t, run["nominal.tension"], "k--", lw=1.0, label="nominal")
    d.plot(t, run["formation.spin_rate"], lw=1.1, label="formation")
    d.plot(t, run["hub.spin_rate"], lw=0.9, label="hub")
    d.plot(t, run["nominal.spin_rate"], "k--", lw=1.0, label="nominal")
    a.set_ylabel("tether length" + _unit(run, "tether1.L"))
    b.set_ylabel("deployment speed" + _unit(run, "tether1.L_dot"))
    c.set_ylabel("tension" + _unit(run, "tether1.tension"))
    d.set_ylabel("spin rate" + _unit(run, "formation.spin_rate"))
    for k in ks:
        e.plot(run[f"sat{k}.x_cm"], run[f"sat{k}.y_cm"], lw=0.9, label=f"satellite {k}")
    e.plot([0.0], [0.0], "k+", ms=10)
    e.set_aspect("equal", adjustable="datalim")
    e.set_xlabel("x about the CM" + _unit(run, "sat1.x_cm"))
    e.set_ylabel("y about the CM" + _unit(run, "sat1.y_cm"))
    f.plot(t, np.degrees(run["tether1.alpha_c"]), color="C3", lw=0.9)
    f.set_ylabel(r"$\alpha_{c1}$ [deg]")
    for ax, letter in zip(axes, "abcdef"):
        _panel_letter(ax, letter)
        ax.grid(True, alpha=0.3)
        if ax is not e:
            ax.set_xlabel("t [s]")
    for ax in (a, b, c, d):
        ax.legend(fontsize=7, ncol=2)
    e.legend(fontsize=7)
    fig.suptitle("Spatial formation (paper Fig. 5): " + run.summary.get("scenario", {}).get("name", ""))
    return _finish(fig, save, formats)


def fig6(run, save: Optional[str] = None, formats: Sequence[str] = ("png", "svg")) -> Figure:
    """Paper Fig. 6: the spatial formation with rigid satellites and rate damping (eq. 25).

    (a) hub body rates w_x, w_y, w_z, (b) satellite-1 body rates, (c) angles alpha_ck between the
    hub and the tethers, (d) angle alpha_1 between satellite 1 and its tether, (e) hub control
    torque M_theta, (f) satellite-1 damping torque M_z.
    """
    ks = _indices(run, "tether", "alpha_c")
    need = ["hub.w_x", "hub.w_y", "hub.w_z", "hub.M_theta", "sat1.w_x", "sat1.w_y", "sat1.w_z", "sat1.alpha", "sat1.M_z"]
    _need(run, need + ([] if ks else ["tether1.alpha_c"]), "kosmodyn.plot.fig6")
    fig, axes = _grid(6, 2, width=5.6, height=3.1)
    t = run.time
    a, b, c, d, e, f = axes
    for q in ("w_x", "w_y", "w_z"):
        a.plot(t, run[f"hub.{q}"], lw=1.0, label=rf"$\omega_{{{q[-1]}}}$")
        b.plot(t, run[f"sat1.{q}"], lw=1.0, label=rf"$\omega_{{{q[-1]}}}$")
    a.set_ylabel("hub rate" + _unit(run, "hub.w_x"))
    b.set_ylabel("satellite 1 rate" + _unit(run, "sat1.w_x"))
    for k in ks:
        c.plot(t, np.degrees(run[f"tether{k}.alpha_c"]), lw=0.9, label=rf"$\alpha_{{c{k}}}$")
    c.set_ylabel(r"$\alpha_{ck}$ [deg]")
    d.plot(t, np.degrees(run["sat1.alpha"]), color="C3", lw=0.9)
    d.set_ylabel(r"$\alpha_1$ [deg]")
    e.plot(t, run["hub.M_theta"], color="C2", lw=0.9)
    e.set_ylabel(r"$M_\theta$ (hub)" + _unit(run, "hub.M_theta"))
    f.plot(t, run["sat1.M_z"], color="C4", lw=0.9)
    f.set_ylabel(r"$M_z$ (satellite 1)" + _unit(run, "sat1.M_z"))
    for ax, letter in zip(axes, "abcdef"):
        _panel_letter(ax, letter)
        ax.grid(True, alpha=0.3)
        ax.set_xlabel("t [s]")
    for ax in (a, b, c):
        ax.legend(fontsize=7, ncol=3)
    fig.suptitle("Spatial formation, rigid satellites (paper Fig. 6): " + run.summary.get("scenario", {}).get("name", ""))
    return _finish(fig, save, formats)
