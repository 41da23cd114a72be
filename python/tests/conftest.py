import os

import pytest

import kosmodyn

# A torque-free triaxial rigid body (built-in kind rigid_body). Line numbers matter: tests
# check messages against them.
TORQUE_FREE = """\
name: torque_free
description: triaxial body, no torque
kind: rigid_body           # built-in kind
integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}
run:
  t_final: 200 s
  output_interval: 0.5 s
body:
  principal_moments: [10 kg m^2, 20 kg m^2, 30 kg m^2]
initial_rate: [0.1, 0.02 rad/s, 0.05]   # near the minor axis: bounded motion
"""


@pytest.fixture
def torque_free_text():
    return TORQUE_FREE


@pytest.fixture
def source_dir():
    return os.environ.get("KOSMODYN_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
