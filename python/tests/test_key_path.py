"""Scenario.set/get address list elements by name too: the one key-path walker of the campaign
(src/kosmodyn/scenario/key_path.hpp)."""
import os

import pytest

import kosmodyn


def test_set_and_get_a_list_element_by_name(source_dir):
    sc = kosmodyn.Scenario.from_file(os.path.join(source_dir, "scenarios", "examples", "gyrostat_stabilised.yaml"))
    assert sc.get("rotors[wheel_y].speed") == "3000 rpm"
    sc.set("rotors[wheel_y].speed", "100 rpm")
    assert "    speed: 100 rpm" in sc.yaml
    assert sc.get("rotors[0].speed") == "100 rpm"
    with pytest.raises(kosmodyn.ScenarioError, match=r"rotors\[wheel_x\]: expected the name of an element of the list \(wheel_y\)"):
        sc.set("rotors[wheel_x].speed", 0)
    with pytest.raises(kosmodyn.ScenarioError, match=r"rotors\[\*\]: expected one list element"):
        sc.set("rotors[*].speed", 0)
