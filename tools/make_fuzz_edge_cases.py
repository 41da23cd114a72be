#!/usr/bin/env python3
"""Writes the loader's edge cases (issue 19) as small seed files into fuzz/corpus/edge_*.yaml.

Each case is a short valid scenario (rigid_body, constant torque) with one thing changed, so that
the fuzzer starts from inputs that reach the checks the issue lists. Run from the repository root:
    python3 tools/make_fuzz_edge_cases.py
The files are committed; rerun only after changing the cases below.
"""
import os
import sys

BASE = (
    "name: edge\n"
    "kind: rigid_body\n"
    "integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}\n"
    "run: {t_final: 10 s, output_interval: 1 s}\n"
    "body:\n"
    "  name: sat\n"
    "  inertia: {value: [[120, 0, 0], [0, 180, 0], [0, 0, 210]], unit: kg m^2}\n"
    "initial_attitude: {angles: [30 deg, -10 deg, 5 deg], sequence: 3-2-1}\n"
    "torque: {body: [0.1 N m, 0, 0]}\n"
)


def sub(old: str, new: str) -> bytes:
    assert old in BASE, old
    return BASE.replace(old, new, 1).encode("latin-1")  # \xNN in a case is that raw byte


CASES = {
    "valid": BASE.encode(),
    "second_document": (BASE + "---\n" + BASE).encode(),
    "document_end_then_text": (BASE + "...\nname: other\n").encode(),
    "unknown_tag": sub("t_final: 10 s", "t_final: !foo 10"),
    "str_tag_number": sub("output_interval: 1 s", "output_interval: !!str 1"),
    "float_tag": sub("rtol: 1e-10", "rtol: !!float 1e-10"),
    "non_utf8_description": sub("name: edge\n", "name: edge\ndescription: caf\xe9\n"),
    "non_utf8_key": sub("name: edge\n", "name: edge\n\xff\xfe: 1\n"),
    "non_utf8_comment": sub("name: edge\n", "name: edge # \xc3\x28\n"),
    "huge_number": sub("t_final: 10 s", "t_final: 1e308 s"),
    "overflow_number": sub("t_final: 10 s", "t_final: 1e400 s"),
    "huge_integer": sub("name: sat", "name: sat\n  count: 99999999999999999999"),
    "nan_value": sub("rtol: 1e-10", "rtol: .nan"),
    "nan_word": sub("t_final: 10 s", "t_final: NaN s"),
    "inf_value": sub("t_final: 10 s", "t_final: .inf"),
    "negative_inf": sub("[0.1 N m, 0, 0]", "[-.inf, 0, 0]"),
    "duplicate_key": sub("name: edge\n", "name: edge\nname: again\n"),
    "duplicate_nested_key": sub("  name: sat\n", "  name: sat\n  name: sat2\n"),
    "alias_bomb": (
        "a: &a [x, x, x, x, x, x, x, x, x]\n"
        "b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
        "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
        "d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
        "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n"
        "f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
        "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]\n"
        "name: bomb\nkind: rigid_body\nrun: {t_final: *g, output_interval: *g}\n"
    ).encode(),
    # The same bomb inside a key the loader reads (a 3-vector), so the refusal comes after the expansion.
    "alias_bomb_known_key": sub("torque: {body: [0.1 N m, 0, 0]}\n", "torque: {body: [0.1 N m, 0, 0]}\n"
        "initial_rate: [&a [1, 1, 1, 1, 1, 1, 1, 1, 1], &b [*a, *a, *a, *a, *a, *a, *a, *a, *a],"
        " &c [*b, *b, *b, *b, *b, *b, *b, *b, *b], &d [*c, *c, *c, *c, *c, *c, *c, *c, *c],"
        " &e [*d, *d, *d, *d, *d, *d, *d, *d, *d], [*e, *e, *e, *e, *e, *e, *e, *e, *e]]\n"),
    "alias_value": sub("run: {t_final: 10 s, output_interval: 1 s}", "run: {t_final: &t 10 s, output_interval: *t}"),
    "merge_key": sub("run: {t_final: 10 s, output_interval: 1 s}", "defaults: &d {t_final: 10 s}\nrun: {<<: *d, output_interval: 1 s}"),
    "tiny_max_step": sub("atol: 1e-12}", "atol: 1e-12, max_step: 1e-300}"),
    "tiny_fixed_step": sub("method: dopri5, rtol: 1e-10, atol: 1e-12", "method: rk4, fixed_step: 1e-300"),
    "huge_tolerances": sub("rtol: 1e-10, atol: 1e-12", "rtol: 1e308, atol: 1e308"),
    "tiny_tolerances": sub("rtol: 1e-10, atol: 1e-12", "rtol: 1e-300, atol: 1e-300"),
    "tiny_output_interval": sub("output_interval: 1 s", "output_interval: 1e-300 s"),
    "huge_max_steps": sub("atol: 1e-12}", "atol: 1e-12, max_steps: 99999999999999999999}"),
    "wrong_unit": sub("t_final: 10 s", "t_final: 10 kg"),
    "unit_mapping": sub("t_final: 10 s", "t_final: {value: 10, unit: min}"),
    "wrong_type_list": sub("t_final: 10 s", "t_final: [1, 2]"),
    "wrong_type_map": sub("t_final: 10 s", "t_final: {a: 1}"),
    "empty_value": sub("t_final: 10 s", "t_final:"),
    "null_value": sub("t_final: 10 s", "t_final: ~"),
    "bool_value": sub("t_final: 10 s", "t_final: true"),
    "unknown_key": sub("name: edge\n", "name: edge\nnmae: typo\n"),
    "unknown_kind": sub("kind: rigid_body", "kind: rigid_bdy"),
    "short_vector": sub("[0.1 N m, 0, 0]", "[0.1 N m, 0]"),
    "long_vector": sub("[0.1 N m, 0, 0]", "[0.1 N m, 0, 0, 0]"),
    "bad_inertia": sub("[[120, 0, 0], [0, 180, 0], [0, 0, 210]]", "[[1, 0, 0], [0, 1, 0], [0, 0, 5]]"),
    "negative_inertia": sub("[[120, 0, 0], [0, 180, 0], [0, 0, 210]]", "[[-120, 0, 0], [0, 180, 0], [0, 0, 210]]"),
    "deep_nesting": ("name: deep\nkind: rigid_body\nbody: " + "[" * 200 + "]" * 200 + "\n").encode(),
    "deep_maps": ("name: deep\nkind: rigid_body\nbody: " + "{a: " * 100 + "1" + "}" * 100 + "\n").encode(),
    "not_a_map": b"- just\n- a list\n",
    "scalar_only": b"42\n",
    "empty": b"",
    "nul_byte": sub("name: edge", "name: ed\x00ge"),
    "bom": b"\xef\xbb\xbf" + BASE.encode(),
    "crlf": BASE.replace("\n", "\r\n").encode(),
    "tab_indent": sub("  name: sat", "\tname: sat"),
    "unterminated_quote": sub("name: edge", 'name: "edge'),
    "long_key": sub("name: edge\n", "name: edge\n" + "k" * 1000 + ": 1\n"),
    "integer_key": sub("name: edge\n", "name: edge\n1: 1\n"),
    "complex_key": sub("name: edge\n", "name: edge\n? [a, b]\n: 1\n"),
    "bad_name_chars": sub("name: edge", "name: ../../etc"),
    "hex_number": sub("t_final: 10 s", "t_final: 0x10"),
    "minus_zero": sub("t_final: 10 s", "t_final: -0.0 s"),
    "subnormal": sub("t_final: 10 s", "t_final: 4.9e-324 s"),
    "unit_power": sub("kg m^2", "kg m^99999999999"),
    "unit_garbage": sub("kg m^2", "kg m^2 ^ ^ /"),
}


def main() -> int:
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "corpus")
    os.makedirs(root, exist_ok=True)
    for name, data in CASES.items():
        if isinstance(data, str):
            data = data.encode("latin-1")
        with open(os.path.join(root, "edge_" + name + ".yaml"), "wb") as f:
            f.write(data)
    print(f"wrote {len(CASES)} edge cases to fuzz/corpus/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
