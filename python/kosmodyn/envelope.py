"""Momentum and torque envelopes of reaction-wheel sets (book §4.6.2), from Python.

The numbers come from the C++ library (control/momentum_envelope.hpp, docs/acs.md "Momentum
envelopes"); this module only passes lists in and returns dicts and SVG text.

    import kosmodyn
    axes = kosmodyn.axis_set("pyramid4")              # 4 unit axes, body frame
    env = kosmodyn.envelope(axes, [1.0] * 4)          # dict: faces, vertices, edges, volume, ...
    env["volume"], env["inscribed_radius"], env["body_axes"]["x"]["capacity"]
    kosmodyn.write_envelope_svg("pyramid.svg", axes, [1.0] * 4)

Bad axes or limits raise ValueError with the library's one-line message.
"""
from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence

from . import _kosmodyn


def axis_set_names() -> List[str]:
    """Names accepted by axis_set()."""
    return list(_kosmodyn._axis_set_names())


def axis_set(name: str) -> List[List[float]]:
    """A named axis set of the book as a list of unit axes [x, y, z] (body axes):
    "orthogonal3", "pyramid4" (alpha = arctan sqrt 2, beta1 = pi/4), "cone5", "cone6",
    "standby3+1"."""
    return [list(a) for a in _kosmodyn._axis_set(name)]


def envelope(axes_B: Sequence[Sequence[float]], limits: Sequence[float], quantity: str = "momentum",
             names: Optional[Sequence[str]] = None) -> Dict[str, Any]:
    """The envelope of wheels with unit axes `axes_B` (one [x, y, z] a wheel) and per-wheel limits
    (N m s for quantity "momentum", N m for "torque"; 0 marks a failed wheel), as the dict that
    `kosmodyn envelope` writes to envelope.json: face_count, vertex_count, edge_count, volume,
    inscribed_radius, circumscribed_radius, chi_min, chi_max, body_axes (capacity, support, chi
    along x, y, z), faces (normal_B, support, centre_B, vertices, free_wheels,
    saturated_wheels), vertices (position_B, wheel_signs), edges, generators, wheels."""
    axes = [[float(c) for c in a] for a in axes_B]
    return _kosmodyn._envelope(axes, [float(h) for h in limits], quantity, list(names or []))


def envelope_svg(axes_B: Sequence[Sequence[float]], limits: Sequence[float], quantity: str = "momentum",
                 title: str = "") -> str:
    """The envelope's picture as SVG text (the same as `kosmodyn envelope` writes)."""
    axes = [[float(c) for c in a] for a in axes_B]
    return _kosmodyn._envelope_svg(axes, [float(h) for h in limits], quantity, title or quantity + " envelope")


def write_envelope_svg(path: "str | os.PathLike[str]", axes_B: Sequence[Sequence[float]], limits: Sequence[float],
                       quantity: str = "momentum", title: str = "") -> None:
    """Writes envelope_svg(...) to `path`."""
    with open(path, "w", encoding="utf-8") as f:
        f.write(envelope_svg(axes_B, limits, quantity, title))
