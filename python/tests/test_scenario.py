"""kosmodyn.Scenario: loading, set(), errors, runs and their arrays."""
import gc
import math
import os
import threading

import numpy as np
import pytest

import kosmodyn

J = np.array([10.0, 20.0, 30.0])  # kg m^2, as in conftest.TORQUE_FREE


def rates(run):
    return np.column_stack([run[f"body.w_B[{i}]"] for i in range(3)])


def test_torque_free_invariants(torque_free_text):
    """Torque-free motion: kinetic energy and |H| are constant (Euler's equations with M = 0).
    Computed here from the recorded body rates and the inertia, independently of the model's
    own energy output. dop853 at rtol 1e-12 over 200 s: 1e-9 relative is a wide margin."""
    run = kosmodyn.Scenario.from_string(torque_free_text).run()
    assert run.ok, run.failure
    w = rates(run)
    T = 0.5 * (J * w * w).sum(axis=1)
    H = np.linalg.norm(J * w, axis=1)
    T0 = 0.5 * (J * np.array([0.1, 0.02, 0.05]) ** 2).sum()
    H0 = np.linalg.norm(J * np.array([0.1, 0.02, 0.05]))
    assert T[0] == pytest.approx(T0, rel=1e-15)
    assert np.max(np.abs(T / T0 - 1.0)) < 1e-9
    assert np.max(np.abs(H / H0 - 1.0)) < 1e-9
    # The inertial angular momentum vector is constant too (all three components).
    H_I = np.column_stack([run[f"body.H_I[{i}]"] for i in range(3)])
    assert np.max(np.abs(H_I - H_I[0])) < 1e-9 * H0
    # The model's energy signal agrees with T computed here.
    assert np.max(np.abs(run["body.T"] - T)) < 1e-12 * T0
    # The motion is not trivial: the rates really change.
    assert np.ptp(w[:, 1]) > 0.01


def test_axisymmetric_precession_matches_closed_form(torque_free_text):
    """J_x = J_y: w_z is constant and the transverse rate turns at lambda = (J_z - J_x)/J_x w_z
    (book ch. 2, Euler's equations for an axisymmetric body)."""
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("body.principal_moments", [20.0, 20.0, 30.0]).set("initial_rate", [0.1, 0.0, 0.05]).set("run.t_final", "100 s")
    run = sc.run()
    lam = (30.0 - 20.0) / 20.0 * 0.05
    t = run.time
    assert np.max(np.abs(run["body.w_B[0]"] - 0.1 * np.cos(lam * t))) < 1e-12
    assert np.max(np.abs(run["body.w_B[1]"] - 0.1 * np.sin(lam * t))) < 1e-12
    assert np.max(np.abs(run["body.w_B[2]"] - 0.05)) < 1e-12


def test_run_arrays_time_units_summary(torque_free_text):
    run = kosmodyn.Scenario.from_string(torque_free_text).run()
    # Grid 0, 0.5, ..., 200 s: 401 rows, no events.
    assert len(run.time) == 401
    assert run.time[0] == 0.0 and run.time[-1] == 200.0
    assert np.all(np.diff(run.time) > 0)
    assert run.reasons[0] == "initial" and run.reasons[-1] in ("grid", "final")
    assert run.units["body.w_B[0]"] == "rad/s"
    assert run.units["body.T"] == "J"
    assert all(len(a) == 401 and a.dtype == np.float64 for a in run.series.values())
    s = run.summary
    assert s["run"]["ok"] is True
    assert s["run"]["output_rows"] == 401
    assert s["scenario"]["name"] == "torque_free"
    assert s["scenario"]["file"] == "<string>"
    assert s["scenario"]["kind"] == "rigid_body"
    assert s["integrator"]["method"] == "dop853"
    assert abs(s["invariants"]["energy_drift"]) < 1e-9
    assert s["final"]["body.w_B[2]"]["unit"] == "rad/s"
    assert s["final"]["body.w_B[2]"]["value"] == run["body.w_B[2]"][-1]


def test_parameter_change_is_visible(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("run.t_final", "5 s")
    sc.set("initial_rate", ["0.2 rad/s", 0, 0])
    run = sc.run()
    assert run.time[-1] == 5.0 and len(run.time) == 11
    # Spin about a principal axis: w stays (0.2, 0, 0) and T = 0.5 * 10 * 0.04 = 0.2 J.
    assert run["body.T"][-1] == pytest.approx(0.2, rel=1e-12)
    assert np.max(np.abs(run["body.w_B[0]"] - 0.2)) < 1e-12
    assert sc.get("run.t_final") == "5 s"
    assert sc.t_final == 5.0
    # A number is SI: 30 s.
    sc.set("run.t_final", 30)
    assert sc.t_final == 30.0
    # A constant body torque about z: w_z = M t / J_z exactly (no coupling while w_y = 0, w_x along x).
    sc.set("torque.body", [0, 0, "0.3 N m"]).set("initial_rate", [0, 0, 0])
    run = sc.run()
    assert run["body.w_B[2]"][-1] == pytest.approx(0.3 * 30.0 / 30.0, rel=1e-10)


def test_set_keeps_lines_and_comments(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("run.t_final", "50 s")
    sc.set("initial_rate[1]", 0.03)
    sc.set("integrator.max_step", "2 s")  # new key in a flow mapping
    lines = sc.yaml.splitlines()
    assert lines[5] == "  t_final: 50 s"
    assert lines[9] == "initial_rate: [0.1, 0.03, 0.05]   # near the minor axis: bounded motion"
    assert lines[3] == "integrator: {method: dop853, rtol: 1e-12, atol: 1e-14, max_step: 2 s}"
    assert "# built-in kind" in lines[2]
    assert len(lines) == len(torque_free_text.splitlines())
    # A new top-level section goes to the end: every earlier line keeps its number.
    sc.set("torque.body", [0, 0, 0])
    assert sc.yaml.splitlines()[:10] == lines[:10]
    assert sc.yaml.splitlines()[10] == "torque: {body: [0, 0, 0]}"
    # Still the user's line numbers in a later error.
    with pytest.raises(kosmodyn.ScenarioError, match=r"^<string>:9: body\.principal_moments: "):
        sc.set("body.principal_moments", [10, 20])
    assert not sc._h.renumbered
    # A new key of a nested block section: on a new line before the section's first key.
    sc.set("body.name", "probe")
    lines = sc.yaml.splitlines()
    assert lines[7] == "body:" and lines[8] == "  name: probe" and lines[9].startswith("  principal_moments: ")
    assert ("probe.w_B[0]", "rad/s") in sc.signals  # the body's name prefixes its signals
    assert not sc._h.renumbered


def test_set_list_element_in_a_file(source_dir):
    """rotors[0].speed in scenarios/examples/gyrostat_stabilised.yaml: a momentum wheel along the
    intermediate axis keeps the spin about it stable; without it the body flips (the
    intermediate-axis theorem), so w_y changes sign."""
    sc = kosmodyn.Scenario.from_file(os.path.join(source_dir, "scenarios", "examples", "gyrostat_stabilised.yaml"))
    sc.set("run.t_final", "300 s")
    with_wheel = sc.run()
    assert "    speed: 3000 rpm" in sc.yaml
    sc.set("rotors[0].speed", "0 rpm")
    assert "    speed: 0 rpm" in sc.yaml
    without = sc.run()
    assert with_wheel["wheel_y.Omega"][0] == pytest.approx(3000 * 2 * math.pi / 60, rel=1e-15)
    assert np.all(without["wheel_y.Omega"] == 0.0)
    assert with_wheel["body.w_B[1]"].min() > 0.15      # stable: stays near 0.2 rad/s
    assert without["body.w_B[1]"].min() < -0.15        # flipped
    with pytest.raises(kosmodyn.ScenarioError, match=r"gyrostat_stabilised\.yaml:16: rotors\[0\]\.speed: expected an angular rate"):
        sc.set("rotors[0].speed", "3000 m")
    with pytest.raises(kosmodyn.ScenarioError, match=r"rotors\[1\]: expected an index below 1"):
        sc.set("rotors[1].speed", 0)


def test_bad_key_raises_with_path_and_line(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text, name="mine.yaml")
    before = sc.yaml
    with pytest.raises(kosmodyn.ScenarioError) as e:
        sc.set("run.t_finall", "100 s")
    msg = str(e.value)
    assert msg.startswith("mine.yaml:6: run.t_finall: ")
    assert "did you mean 't_final'" in msg
    assert sc.yaml == before  # unchanged after a refused set
    with pytest.raises(kosmodyn.ScenarioError, match=r"^mine\.yaml:6: run\.t_final: expected a time .*got \"5 kg\""):
        sc.set("run.t_final", "5 kg")
    with pytest.raises(kosmodyn.ScenarioError, match=r"^mine\.yaml:6: run\.t_final: expected .*> 0"):
        sc.set("run.t_final", -1.0)
    with pytest.raises(kosmodyn.ScenarioError, match=r"^mine\.yaml:10: initial_rate\[3\]: expected an index below 3"):
        sc.set("initial_rate[3]", 1.0)
    with pytest.raises(kosmodyn.ScenarioError, match=r"^mine\.yaml:\d+: run\.t_final: expected a list to index"):
        sc.set("run.t_final[0]", 1.0)
    with pytest.raises(kosmodyn.ScenarioError, match=r"key path 'run\.\.x'"):
        sc.set("run..x", 1.0)
    assert sc.yaml == before
    # ScenarioError is a ValueError, so generic handlers catch it too.
    assert issubclass(kosmodyn.ScenarioError, ValueError)


def test_load_errors_name_file_and_line(torque_free_text, tmp_path):
    bad = torque_free_text.replace("output_interval: 0.5 s", "output_interval: fast")
    with pytest.raises(kosmodyn.ScenarioError, match=r"^<string>:7: run\.output_interval: expected a time"):
        kosmodyn.Scenario.from_string(bad)
    path = tmp_path / "sc.yaml"
    path.write_text(torque_free_text.replace("initial_rate:", "initial_rte:"))
    with pytest.raises(kosmodyn.ScenarioError, match=r"sc\.yaml:10: initial_rte: expected a known key \(did you mean 'initial_rate'\?\)"):
        kosmodyn.Scenario.from_file(path)
    with pytest.raises(kosmodyn.ScenarioError, match=r"nope\.yaml: expected a readable scenario file"):
        kosmodyn.Scenario.from_file(tmp_path / "nope.yaml")
    with pytest.raises(kosmodyn.ScenarioError, match=r"expected valid YAML"):
        kosmodyn.Scenario.from_string("name: [unclosed\n")
    # From a file: the messages name the file, and set() keeps doing so.
    path.write_text(torque_free_text)
    sc = kosmodyn.Scenario.from_file(path)
    assert sc.file == str(path) and sc.kind == "rigid_body" and sc.name == "torque_free"
    with pytest.raises(kosmodyn.ScenarioError, match=rf"^{str(path)}:10: initial_rate: "):
        sc.set("initial_rate", "fast")


def test_arrays_survive_deletion(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    run = sc.run()
    w = run["body.w_B[0]"]
    t = run.time
    series = run.series
    expected_w = w.copy()
    assert w.flags.owndata and w.base is None  # numpy owns the memory: no view into C++
    del sc, run
    gc.collect()
    # Allocate and run again so freed memory would be reused if anything still pointed at it.
    other = kosmodyn.Scenario.from_string(torque_free_text.replace("0.1, 0.02", "0.3, 0.01")).run()
    del other
    gc.collect()
    np.testing.assert_array_equal(w, expected_w)
    assert t[-1] == 200.0 and len(series["body.T"]) == 401
    w[0] = 42.0  # writable, it is ours
    assert w[0] == 42.0


def test_runs_are_independent_and_repeatable(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    a = sc.run()
    b = sc.run()
    np.testing.assert_array_equal(a["body.w_B[1]"], b["body.w_B[1]"])
    c = sc.copy().set("initial_rate[0]", 0.2).run()
    assert c["body.w_B[0]"][0] == 0.2 and a["body.w_B[0]"][0] == 0.1


def test_gil_released_during_run(torque_free_text):
    """While a run is in C++, another Python thread keeps running (the GIL is released).
    A run of ~1e6 steps on fixed-step rk4; the main thread counts its loop iterations
    between "run started" and "run ended": with the GIL held it could do only the few that
    fit in one switch interval before the call."""
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("integrator", {"method": "rk4", "fixed_step": "0.0005 s"}).set("run.t_final", "400 s")
    state = {"started": False, "done": False}
    out = {}

    def work():
        state["started"] = True
        out["run"] = sc.run()
        state["done"] = True

    th = threading.Thread(target=work)
    th.start()
    while not state["started"]:
        pass
    count = 0
    while not state["done"]:
        count += 1
    th.join()
    assert out["run"].ok
    assert count > 10000
    # Two runs in parallel threads give the same numbers as one alone.
    results = [None, None]

    def run_into(i):
        results[i] = kosmodyn.Scenario.from_string(torque_free_text).run()

    ths = [threading.Thread(target=run_into, args=(i,)) for i in range(2)]
    for x in ths:
        x.start()
    for x in ths:
        x.join()
    np.testing.assert_array_equal(results[0]["body.w_B[2]"], results[1]["body.w_B[2]"])


def test_csv_round_trip(torque_free_text, tmp_path):
    run = kosmodyn.Scenario.from_string(torque_free_text).set("run.t_final", "10 s").run()
    run.to_csv(str(tmp_path / "timeseries.csv"))
    back = kosmodyn.Run.from_files(str(tmp_path / "timeseries.csv"))
    np.testing.assert_array_equal(back.time, run.time)
    for n in run.series:
        np.testing.assert_array_equal(back[n], run[n])  # %.17g round-trips doubles exactly
        assert back.units[n] == run.units[n]


def test_registry_and_kinds():
    assert "rigid_body" in kosmodyn.kinds()
    assert kosmodyn.builtin_registry().describe("rigid_body")
    with pytest.raises(kosmodyn.ScenarioError, match=r"kind: expected one of"):
        kosmodyn.Scenario.from_string("name: x\nkind: nothing\nrun: {t_final: 1 s, output_interval: 1 s}\n")


def test_value_types(torque_free_text):
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("initial_rate", np.array([0.1, 0.0, 0.0]))           # numpy array
    sc.set("run.t_final", np.float64(12.5))                      # numpy scalar
    sc.set("run.output_interval", {"value": 500, "unit": "ms"})  # value/unit mapping
    assert sc.output_interval == pytest.approx(0.5, rel=1e-15)
    assert sc.t_final == 12.5
    assert sc.get("initial_rate") == [0.1, 0, 0]
    assert sc.get("torque.body") is None
    with pytest.raises(ValueError, match="finite"):
        sc.set("run.t_final", math.inf)
    with pytest.raises(TypeError):
        sc.set("run.t_final", object())


def test_failed_run_is_reported_not_raised(torque_free_text):
    """rk4 with 5 s steps at rates of 10-30 rad/s diverges: the state turns NaN in the second
    step (t = 10 s). The run comes back with ok False and the loop's one-line reason; the rows
    recorded before the failure are kept, in time order."""
    sc = kosmodyn.Scenario.from_string(torque_free_text)
    sc.set("integrator", {"method": "rk4", "fixed_step": "5 s"}).set("initial_rate", [10, 20, 30]).set("run.t_final", "2000 s")
    run = sc.run()
    assert not run.ok
    assert run.failure.startswith("run failed: t = 10.000000 s: ")
    assert "is NaN" in run.failure
    assert run.summary["run"]["ok"] is False
    assert run.time[-1] == 5.0 and np.all(np.diff(run.time) > 0)
    assert all(np.all(np.isfinite(a)) for a in run.series.values())


@pytest.mark.parametrize("rel", ["examples/intermediate_axis_flip.yaml", "paper/fig3_nominal.yaml"])
def test_memory_run_equals_the_cli_run(source_dir, tmp_path, rel):
    """The in-memory run and `kosmodyn run` (CSV recorder, files) give the same rows and the same
    numbers, bit for bit (the CSV holds shortest round-trip decimals), and the same summary up
    to the wall time."""
    binary = os.environ.get("KOSMODYN_BINARY", "")
    if not binary or not os.path.exists(binary):
        pytest.skip("kosmodyn binary not given (KOSMODYN_BINARY, set by ctest)")
    import json
    import subprocess

    path = os.path.join(source_dir, "scenarios", *rel.split("/"))
    if not os.path.exists(path):
        pytest.skip(f"{path} not in this tree")
    out = tmp_path / "out"
    subprocess.run([binary, "run", path, "--out", str(out)], check=True, capture_output=True)
    cli = kosmodyn.Run.from_files(str(out / "timeseries.csv"))
    mem = kosmodyn.Scenario.from_file(path).run()
    np.testing.assert_array_equal(cli.time, mem.time)
    assert cli.signals == mem.signals
    for n in mem.series:
        np.testing.assert_array_equal(cli[n], mem[n])
        assert cli.units[n] == mem.units[n]
    s_cli = json.loads((out / "summary.json").read_text())
    s_mem = mem.summary
    for s in (s_cli, s_mem):
        s["run"].pop("wall_time_s")
    assert s_cli == s_mem
    assert mem.events == s_mem["events"]


def test_hardening_errors_are_kosmodyn_messages(torque_free_text):
    """Issue 19: each bad call raises kosmodyn's one-line message at the call that is wrong."""
    sc = kosmodyn.Scenario.from_string(torque_free_text, name="t.yaml")
    with pytest.raises(ValueError, match=r"expected a list index below 1000000000, got '99999999999999999999'"):
        sc.set("initial_rate[99999999999999999999]", 1.0)
    with pytest.raises(ValueError, match=r"lone surrogate"):
        sc.set("description", "bad \udc80")
    with pytest.raises(ValueError, match=r"lone surrogate"):
        sc.set("body\udc80", 1.0)
    with pytest.raises(kosmodyn.ScenarioError, match=r"integrator.max_step: expected a time >= 1e-09 s"):
        sc.set("integrator.max_step", 1e-300)
    with pytest.raises(kosmodyn.ScenarioError, match=r"integrator.rtol: expected a number in \[1e-14, 0.1\]"):
        sc.set("integrator.rtol", 1e308)
    # The scenario is unchanged and still runs.
    assert sc.run().ok
    with pytest.raises(kosmodyn.ScenarioError, match=r"t.yaml:11: \(top level\): expected one YAML document per scenario file"):
        kosmodyn.Scenario.from_string(torque_free_text + "---\nname: x\n", name="t.yaml")
