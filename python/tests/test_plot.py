"""kosmodyn.plot: the panels show the signals they name, files are written as PNG and SVG."""
import os

import numpy as np
import pytest

import kosmodyn
import kosmodyn.plot as kp


def fake_run(names, n=50, units="m"):
    """A Run with known columns (signal k = k + sin(t)), to check what each panel draws."""
    t = np.linspace(0.0, 10.0, n)
    series = {name: k + np.sin(t) for k, name in enumerate(names)}
    return kosmodyn.Run({
        "ok": True, "failure": "", "t_end_s": 10.0, "time": t, "series": series,
        "units": {name: units for name in names}, "reasons": ["grid"] * n,
        "events": [{"t_s": 2.0, "name": "program.t1", "index": 0}],
        "summary": {"scenario": {"name": "fake", "kind": "fake"}},
    })


def check_files(stem):
    with open(stem + ".png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    with open(stem + ".svg", encoding="utf-8") as f:
        assert "<svg" in f.read(2000)
    assert os.path.getsize(stem + ".png") > 10000


def line_data(ax):
    return [np.asarray(l.get_ydata()) for l in ax.lines]


PLANAR = ["l", "l_dot", "theta", "theta_t", "theta_dot", "theta_t_dot", "F_c", "M_theta"]


def test_signals_plot_any_signals(torque_free_text, tmp_path):
    run = kosmodyn.Scenario.from_string(torque_free_text).run()
    stem = str(tmp_path / "rates")
    fig = kp.signals(run, [["body.w_B[0]", "body.w_B[1]", "body.w_B[2]"], "body.T"], save=stem)
    check_files(stem)
    a, b = fig.axes
    assert len(a.lines) == 3
    np.testing.assert_array_equal(a.lines[1].get_ydata(), run["body.w_B[1]"])
    np.testing.assert_array_equal(b.lines[0].get_xdata(), run.time)
    assert b.get_ylabel() == "body.T [J]"
    with pytest.raises(KeyError, match="body.nothing"):
        kp.signals(run, ["body.nothing"])


def test_fig3_panels(tmp_path):
    run = fake_run(PLANAR)
    r0 = fake_run(PLANAR)
    stem = str(tmp_path / "fig3")
    fig = kp.fig3(run, r0, save=stem)
    check_files(stem)
    axes = fig.axes
    assert len(axes) == 6
    np.testing.assert_array_equal(line_data(axes[0])[0], run["l"])
    np.testing.assert_array_equal(line_data(axes[1])[0], run["l_dot"])
    np.testing.assert_array_equal(line_data(axes[2])[0], run["theta_dot"])
    np.testing.assert_array_equal(line_data(axes[2])[1], run["theta_t_dot"])
    np.testing.assert_array_equal(line_data(axes[3])[0], run["F_c"])
    np.testing.assert_array_equal(line_data(axes[5])[0], r0["F_c"])
    assert len(kp.fig3(run).axes) == 4
    with pytest.raises(KeyError, match="F_c"):
        kp.fig3(fake_run(["l", "l_dot", "theta_dot", "theta_t_dot"]))


def spatial_names(n_sat=3):
    names = ["hub.w_x", "hub.w_y", "hub.w_z", "hub.spin_rate", "hub.M_theta", "formation.spin_rate",
             "nominal.l", "nominal.l_dot", "nominal.tension", "nominal.spin_rate"]
    for k in range(1, n_sat + 1):
        names += [f"tether{k}.{q}" for q in ("L", "L_dot", "tension", "alpha_c")]
        names += [f"sat{k}.{q}" for q in ("alpha", "x_cm", "y_cm", "w_x", "w_y", "w_z", "M_z")]
    return names


def test_fig5_and_fig6_panels(tmp_path):
    run = fake_run(spatial_names())
    fig = kp.fig5(run, save=str(tmp_path / "fig5"))
    check_files(str(tmp_path / "fig5"))
    a, b, c, d, e, f = fig.axes
    assert len(a.lines) == 4  # three tethers and the nominal program
    np.testing.assert_array_equal(line_data(a)[2], run["tether3.L"])
    np.testing.assert_array_equal(line_data(a)[3], run["nominal.l"])
    np.testing.assert_array_equal(e.lines[1].get_xdata(), run["sat2.x_cm"])
    np.testing.assert_array_equal(line_data(f)[0], np.degrees(run["tether1.alpha_c"]))
    fig = kp.fig6(run, save=str(tmp_path / "fig6"))
    check_files(str(tmp_path / "fig6"))
    a, b, c, d, e, f = fig.axes
    np.testing.assert_array_equal(line_data(a)[2], run["hub.w_z"])
    np.testing.assert_array_equal(line_data(b)[0], run["sat1.w_x"])
    assert len(c.lines) == 3
    np.testing.assert_array_equal(line_data(d)[0], np.degrees(run["sat1.alpha"]))
    np.testing.assert_array_equal(line_data(e)[0], run["hub.M_theta"])
    np.testing.assert_array_equal(line_data(f)[0], run["sat1.M_z"])
    with pytest.raises(KeyError, match="tether1.L"):
        kp.fig5(fake_run(["l"]))


def paper_scenario(source_dir, name, kind):
    path = os.path.join(source_dir, "scenarios", "paper", name)
    if kind not in kosmodyn.kinds() or not os.path.exists(path):
        pytest.skip(f"kind {kind} or {path} not in this build")
    return kosmodyn.Scenario.from_file(path)


def test_fig3_from_the_planar_scenario(source_dir, tmp_path):
    sc = paper_scenario(source_dir, "fig3_nominal.yaml", "tether_planar")
    run = sc.run()
    assert run.ok, run.failure
    # Paper: 1 km tethers at the end of deployment (fig3_nominal reaches 1000.30 m).
    assert abs(run["l"][-1] - 1000.0) < 1.0
    # Fig. 3d-3e: the same program without hub control (its own scenario file: l(0) = 20 m).
    r0 = kosmodyn.Scenario.from_file(os.path.join(source_dir, "scenarios", "paper", "fig3_no_hub_control.yaml")).run()
    assert r0.ok, r0.failure
    fig = kp.fig3(run, r0, save=str(tmp_path / "fig3"))
    check_files(str(tmp_path / "fig3"))
    np.testing.assert_array_equal(line_data(fig.axes[0])[0], run["l"])


@pytest.mark.parametrize("name,fn", [("fig5.yaml", kp.fig5), ("fig6.yaml", kp.fig6)])
def test_fig5_fig6_from_the_spatial_scenarios(source_dir, tmp_path, name, fn):
    sc = paper_scenario(source_dir, name, "tether_spatial")
    run = sc.run()
    assert run.ok, run.failure
    # The tethers follow the nominal program to its end length (paper: 1 km) within 1 %.
    for k in (1, 2, 3):
        assert abs(run[f"tether{k}.L"][-1] / run["nominal.l"][-1] - 1.0) < 0.01
    stem = str(tmp_path / name[:-5])
    fig = fn(run, save=stem)
    check_files(stem)
    assert len(fig.axes) == 6
    if fn is kp.fig5:
        np.testing.assert_array_equal(line_data(fig.axes[0])[0], run["tether1.L"])
    else:
        np.testing.assert_array_equal(line_data(fig.axes[4])[0], run["hub.M_theta"])
