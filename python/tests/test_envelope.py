"""Wheel envelopes from Python (kosmodyn.envelope): the same numbers as the library's tests, the
digest's corrected book §4.6.2 figures (reference/book_ch3_4.md §2.9, §7 items 16, 18)."""
import math

import pytest

import kosmodyn


def test_pyramid_is_the_rhombic_dodecahedron_with_the_corrected_volume():
    env = kosmodyn.envelope(kosmodyn.axis_set("pyramid4"), [2.0] * 4)
    assert (env["face_count"], env["vertex_count"], env["edge_count"]) == (12, 14, 24)
    assert len(env["faces"]) == 12 and len(env["vertices"]) == 14 and len(env["edges"]) == 24
    assert env["unit"] == "N m s"
    assert env["volume"] == pytest.approx(128 * math.sqrt(3) / 9 * 8, rel=1e-12)  # not the book's 64/3
    assert env["inscribed_radius"] == pytest.approx(2 * math.sqrt(2 / 3) * 2, rel=1e-12)
    assert env["body_axes"]["y"]["capacity"] == pytest.approx(4 * math.sqrt(3) / 3 * 2, rel=1e-12)
    for face in env["faces"]:
        assert len(face["saturated_wheels"]) == 2  # digest A4 item 7


def test_six_wheel_cone_torque_envelope_and_a_failed_wheel():
    axes = kosmodyn.axis_set("cone6")
    env = kosmodyn.envelope(axes, [0.1] * 6, quantity="torque", names=["a", "b", "c", "d", "e", "f"])
    assert env["unit"] == "N m" and env["face_count"] == 30
    assert env["inscribed_radius"] == pytest.approx(8 / 3 * 0.1, rel=1e-12)  # book prints cbrt(3)
    assert env["wheels"][4]["name"] == "e"
    assert kosmodyn.envelope(axes, [1, 1, 0, 1, 1, 1])["face_count"] == 20  # digest §2.9


def test_svg_text_and_bad_input(tmp_path):
    svg = kosmodyn.envelope_svg(kosmodyn.axis_set("standby3+1"), [1.0] * 4, title="3 + 1")
    assert svg.startswith("<?xml") and "<polygon" in svg and svg.rstrip().endswith("</svg>")
    path = tmp_path / "e.svg"
    kosmodyn.write_envelope_svg(path, kosmodyn.axis_set("cone5"), [1.0] * 5)
    assert path.read_text().startswith("<?xml")
    with pytest.raises(ValueError, match="rank 2"):
        kosmodyn.envelope([[1, 0, 0], [0, 1, 0], [math.sqrt(0.5), math.sqrt(0.5), 0]], [1, 1, 1])
    with pytest.raises(ValueError, match="wheel 2"):
        kosmodyn.envelope(kosmodyn.axis_set("orthogonal3"), [1, -1, 1])
    with pytest.raises(ValueError, match="quantity"):
        kosmodyn.envelope(kosmodyn.axis_set("orthogonal3"), [1, 1, 1], quantity="energy")
    with pytest.raises(ValueError, match="pyramid4"):
        kosmodyn.axis_set("tetra")
    assert "standby3+1" in kosmodyn.axis_set_names()
