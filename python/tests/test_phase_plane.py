"""kosmodyn.phase_plane: the drawn switching lines have the relay's slopes -1/tau and intercepts
+-phi_i (book (3.4)), the predicted cycle is the finite-pulse one, and the figure is written.

The module needs numpy and matplotlib only; it is loaded here from its file, so this test runs
without the compiled kosmodyn module:
    /usr/bin/python3 -m pytest --noconftest python/tests/test_phase_plane.py
"""
import importlib.util
import math
import os

import numpy as np
import pytest

_PATH = os.path.join(os.path.dirname(__file__), "..", "kosmodyn", "phase_plane.py")
_spec = importlib.util.spec_from_file_location("kosmodyn_phase_plane", _PATH)
pp = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pp)

# the relay of the C++ tests (tests/phase_plane/test_finite_pulse_cycle.cpp): k1 = 2, k2 = 4
# (tau = 2 s), sigma2 = 2e-3 (phi2 = 1e-3 rad), sigma1 = 1.6e-3 (phi1 = 8e-4 rad);
# eps = 0.01 rad/s^2, dt = 0.02 s (dphi' = 2e-4 rad/s)
K1, K2, S_ON, S_OFF, EPS, DT = 2.0, 4.0, 2e-3, 1.6e-3, 0.01, 0.02


def trajectory():
    t = np.linspace(0.0, 100.0, 500)
    return 1.2e-3 * np.sin(0.2 * t), 2.4e-4 * np.cos(0.2 * t)


def by_gid(ax, gid):
    found = [l for l in ax.lines if l.get_gid() == gid]
    assert len(found) == 1, f"{gid}: {len(found)} lines"
    return found[0]


def slope_and_axis_crossing(line):
    x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
    slope = (y[-1] - y[0]) / (x[-1] - x[0])
    return slope, x[0] - y[0] / slope  # phi where phi' = 0


def test_switching_lines_slopes_and_intercepts(tmp_path):
    phi, rate = trajectory()
    stem = str(tmp_path / "pp")
    fig = pp.phase_plane(phi, rate, K1, K2, S_ON, S_OFF, save=stem)
    for ext, magic in (("png", b"\x89PNG\r\n\x1a\n"), ("svg", b"<?xml")):
        with open(f"{stem}.{ext}", "rb") as f:
            assert f.read(len(magic)) == magic
    assert os.path.getsize(stem + ".png") > 10000
    (ax,) = fig.axes
    tau = K2 / K1
    expected = {"switch-on right": S_ON / K1, "switch-on left": -S_ON / K1,
                "switch-off right": S_OFF / K1, "switch-off left": -S_OFF / K1}
    for gid, phi_i in expected.items():
        slope, crossing = slope_and_axis_crossing(by_gid(ax, gid))
        assert slope == pytest.approx(-1.0 / tau, rel=1e-12)
        assert crossing == pytest.approx(phi_i, rel=1e-12)
        # every drawn point satisfies k1 phi + k2 phi' = +-sigma_i
        line = by_gid(ax, gid)
        s = K1 * np.asarray(line.get_xdata()) + K2 * np.asarray(line.get_ydata())
        np.testing.assert_allclose(s, K1 * phi_i, rtol=1e-12)
    np.testing.assert_array_equal(by_gid(ax, "trajectory").get_xdata(), phi)
    np.testing.assert_array_equal(by_gid(ax, "trajectory").get_ydata(), rate)
    assert ax.get_xlabel() == r"$\varphi$ [rad]" and ax.get_ylabel() == r"$\dot\varphi$ [rad/s]"


def test_vertical_lines_without_rate_feedback():
    phi, rate = trajectory()
    fig = pp.phase_plane(phi, rate, 1.0, 0.0, 1e-3)
    (ax,) = fig.axes
    for gid, phi_i in (("switch-on right", 1e-3), ("switch-on left", -1e-3), ("switch-off right", 1e-3)):
        x = np.asarray(by_gid(ax, gid).get_xdata())
        np.testing.assert_array_equal(x, [phi_i, phi_i])


def test_predicted_cycle_is_the_finite_pulse_one_with_parabolic_arcs():
    phi, rate = trajectory()
    fig = pp.phase_plane(phi, rate, K1, K2, S_ON, accel=EPS, min_on=DT, angle_unit="deg")
    (ax,) = fig.axes
    k = 180.0 / math.pi
    cyc = by_gid(ax, "predicted cycle")
    x, y = np.asarray(cyc.get_xdata()) / k, np.asarray(cyc.get_ydata()) / k
    v, tau, p2 = 0.5 * EPS * DT, K2 / K1, S_ON / K1
    # coast rates +-dphi'/2; switch-on on the tilted lines at phi = +-(phi2 - tau v)
    assert np.max(y) == pytest.approx(v, rel=1e-12) and np.min(y) == pytest.approx(-v, rel=1e-12)
    assert np.any(np.isclose(x, p2 - tau * v, rtol=1e-12))
    # the pulse points lie on 1/2 phi'^2 = -eps phi + C (right) through (phi2 - tau v, v)
    right = (x > 0) & (np.abs(y) < v * (1 - 1e-9))
    assert right.sum() > 10
    C = 0.5 * v * v + EPS * (p2 - tau * v)
    np.testing.assert_allclose(0.5 * y[right] ** 2 + EPS * x[right], C, rtol=1e-12)
    # the swing: the vertex phi2 - tau v + v^2/(2 eps)
    assert np.max(x) == pytest.approx(p2 - tau * v + v * v / (2 * EPS), rel=1e-6)
    # the legend says the period: 8 phi2/dphi' - 4 tau + 2 dt = 40 - 8 + 0.04
    assert "32.04" in cyc.get_label()
    imp = by_gid(ax, "impulsive cycle")
    assert "T = 40 s" in imp.get_label()
    np.testing.assert_allclose(np.abs(np.asarray(imp.get_xdata()) / k), p2, rtol=1e-12)
    _, _, period = pp.finite_pulse_cycle(K1, K2, S_ON, EPS, DT, delay=0.004)
    assert period == pytest.approx(40 - 8 + 0.016 + 0.04, rel=1e-12)  # as the C++ SymmetricClosedForm test
    # opening 8 ms, closing 3 ms: torque p = 0.015 s, dphi' = 1.5e-4; T = 8e-3/1.5e-4 - 8 + 0.032 + 0.03
    x2, y2, period2 = pp.finite_pulse_cycle(K1, K2, S_ON, EPS, DT, delay=0.008, closing_delay=0.003)
    assert period2 == pytest.approx(8e-3 / 1.5e-4 - 8 + 0.032 + 0.03, rel=1e-12)
    assert np.max(y2) == pytest.approx(0.75e-4, rel=1e-12)
    with pytest.raises(ValueError, match="torque time"):
        pp.finite_pulse_cycle(K1, K2, S_ON, EPS, DT, delay=0.03, closing_delay=0.0)


def test_bad_input_refused():
    phi, rate = trajectory()
    with pytest.raises(ValueError, match="same length"):
        pp.phase_plane(phi, rate[:-1], K1, K2, S_ON)
    with pytest.raises(ValueError, match="sigma_off"):
        pp.phase_plane(phi, rate, K1, K2, S_ON, sigma_off=2 * S_ON)
    with pytest.raises(ValueError, match="k1"):
        pp.phase_plane(phi, rate, 0.0, K2, S_ON)
    with pytest.raises(ValueError, match="accel"):
        pp.phase_plane(phi, rate, K1, K2, S_ON, accel=-1.0)
