import os
import sys

import pytest

import kosmodyn

# The test-only kinds (python/tests/testing_module.cpp) are built next to the package.
import _kosmodyn_testing


@pytest.fixture(scope="session")
def registry():
    return _kosmodyn_testing.registry()


# A torque-free triaxial rigid body. Line numbers matter: tests check messages against them.
TORQUE_FREE = """\
name: torque_free
description: triaxial body, no torque
kind: rigid_body_test      # test-only kind (testing_module.cpp)
integrator: {method: dop853, rtol: 1e-12, atol: 1e-14}
run:
  t_final: 200 s
  output_interval: 0.5 s
inertia: [10 kg m^2, 20 kg m^2, 30 kg m^2]
initial_rate: [0.1, 0.02 rad/s, 0.05]   # near the minor axis: bounded motion
"""


@pytest.fixture
def torque_free_text():
    return TORQUE_FREE


@pytest.fixture
def source_dir():
    return os.environ.get("KOSMODYN_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
