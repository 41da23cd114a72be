"""kind spacecraft from Python: build a scenario, edit it with set(), run it, read every signal as
numpy (issue 11: "Python: build and run a spacecraft scenario, read every signal as numpy")."""
import math
import os

import numpy as np
import pytest

import kosmodyn

HERE = os.path.dirname(os.path.abspath(__file__))
ACS = os.path.join(HERE, "..", "..", "scenarios", "acs")


def test_pd_step_overshoot_is_exp_minus_pi():
    """Book §4.5.1 (digest V4): nu = 0.1, xi = sqrt2/2; overshoot exp(-pi) = 4.32 %, from the run's
    own PD angle signal (2 sin(theta/2) of the body about x)."""
    sc = kosmodyn.Scenario.from_file(os.path.join(ACS, "pd_step.yaml"))
    assert sc.kind == "spacecraft"
    run = sc.run()
    assert run.ok, run.failure
    phi = run["pd.angle"]
    step = 2.0 * math.sin(0.5 * math.radians(1.0))
    assert np.max(phi) / step - 1.0 == pytest.approx(math.exp(-math.pi), abs=2e-4)
    # every signal is a numpy column on the same grid, wheels and bus slots included
    for name in ("rw.Omega", "rw.torque", "w_B.x", "truth.w_B.x", "pd.torque", "torque.wheels_B.x"):
        assert run[name].shape == run.t.shape
    # the wheel's torque on the body is the PD's command (no saturation in this run)
    assert np.max(np.abs(run["rw.torque"] - run["pd.torque"])) < 1e-12


def test_set_changes_a_component_key():
    """set() reaches keys inside the component lists: a tenth of the wheel inertia multiplies the
    wheel speed by ten (h = I_M Omega is what the body exchanges). The body's own inertia
    (J_xx - I_M) moves by 1.8e-4 relative with it, and the gains follow J_xx, so the momentum
    histories agree to that order, not to rounding."""
    sc = kosmodyn.Scenario.from_file(os.path.join(ACS, "pd_step.yaml"))
    a = sc.run()
    sc.set("actuators[0].inertia", 0.002)
    sc.set("spacecraft.moments_of_inertia", [100.002, 120.0, 140.0])
    b = sc.run()
    assert a.ok and b.ok
    h_a, h_b = a["rw.Omega"] * 0.02, b["rw.Omega"] * 0.002
    assert np.max(np.abs(b["rw.Omega"])) == pytest.approx(10.0 * np.max(np.abs(a["rw.Omega"])), rel=1e-3)
    assert np.max(np.abs(h_b - h_a)) < 1e-3 * np.max(np.abs(h_a))
