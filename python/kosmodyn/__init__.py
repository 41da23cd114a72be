"""kosmodyn: spacecraft attitude and tethered-formation simulation, from Python.

    import kosmodyn
    sc = kosmodyn.Scenario.from_file("scenarios/default.yaml")   # the paper's Fig. 3 deployment
    sc.set("run.t_final", "100 s")          # re-checked by the scenario loader
    run = sc.run()                          # the GIL is released while it runs
    run.time, run["l"], run.units["l"], run.summary["run"]["ok"]

Bad input raises kosmodyn.ScenarioError (a ValueError) with the loader's one-line message
"FILE:LINE: KEY.PATH: expected ..., got ...".
"""
from __future__ import annotations

import os as _os
from typing import Any, Dict, Iterator, List, Optional, Tuple

import numpy as _np

from . import _kosmodyn
from ._kosmodyn import Registry, ScenarioError, builtin_registry

__version__ = _kosmodyn.__version__
__all__ = ["Scenario", "Run", "ScenarioError", "Registry", "builtin_registry", "kinds", "__version__"]


def kinds() -> List[str]:
    """Names of the built-in scenario kinds (the values `kind:` may take)."""
    return builtin_registry().kinds()


class Run:
    """The result of one run, held in memory.

    Every array is a numpy array that owns its data (a copy made when the run ended), so it
    stays valid after the Scenario and the Run are gone.

    Attributes:
        ok: True when the run reached t_final (or a Stop event) without failing.
        failure: one line "run failed: t = ... s: ..." when not ok, else "".
        t_end: time the run ended [s].
        time: the time column [s] (grid points, events before and after, the end).
        series: dict signal name -> numpy array, in the system's signal order.
        units: dict signal name -> SI unit text.
        reasons: why each row was recorded ("initial", "grid", "event_before", ...).
        events: list of {"t_s", "name", "index"}.
        summary: the summary.json document as a dict.
    """

    def __init__(self, data: Dict[str, Any]):
        self.ok: bool = data["ok"]
        self.failure: str = data["failure"]
        self.t_end: float = data["t_end_s"]
        self.time: _np.ndarray = data["time"]
        self.series: Dict[str, _np.ndarray] = data["series"]
        self.units: Dict[str, str] = data["units"]
        self.reasons: List[str] = data["reasons"]
        self.events: List[Dict[str, Any]] = data["events"]
        self.summary: Dict[str, Any] = data["summary"]

    @classmethod
    def from_files(cls, csv_path: str, summary_path: Optional[str] = None) -> "Run":
        """A Run read back from `kosmodyn run` output: timeseries.csv and, when given (or found
        beside it), summary.json. Reasons are not in the CSV and read as "unknown"."""
        import json

        with open(csv_path, encoding="utf-8") as f:
            header = f.readline().rstrip("\n").split(",")
        data = _np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
        names, units = [], {}
        for cell in header[1:]:
            name, _, unit = cell.partition(" [")
            names.append(name)
            units[name] = unit[:-1] if unit.endswith("]") else unit
        if summary_path is None:
            candidate = _os.path.join(_os.path.dirname(csv_path), "summary.json")
            summary_path = candidate if _os.path.exists(candidate) else None
        summary: Dict[str, Any] = {}
        if summary_path:
            with open(summary_path, encoding="utf-8") as f:
                summary = json.load(f)
        run = summary.get("run", {})
        return cls({
            "ok": bool(run.get("ok", True)),
            "failure": run.get("failure", ""),
            "t_end_s": float(run.get("t_end_s", data[-1, 0] if len(data) else 0.0)),
            "time": _np.ascontiguousarray(data[:, 0]),
            "series": {n: _np.ascontiguousarray(data[:, i + 1]) for i, n in enumerate(names)},
            "units": units,
            "reasons": ["unknown"] * len(data),
            "events": summary.get("events", []),
            "summary": summary,
        })

    @property
    def t(self) -> _np.ndarray:
        """Same as `time`."""
        return self.time

    @property
    def signals(self) -> List[str]:
        """Signal names in the system's order."""
        return list(self.series.keys())

    def __getitem__(self, name: str) -> _np.ndarray:
        try:
            return self.series[name]
        except KeyError:
            raise KeyError(f"no signal '{name}' in this run; signals: {', '.join(self.series)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.series

    def __iter__(self) -> Iterator[str]:
        return iter(self.series)

    def matching(self, prefix: str) -> List[str]:
        """Signal names that start with `prefix` (e.g. "tether1." or "body.w_B")."""
        return [n for n in self.series if n.startswith(prefix)]

    def label(self, name: str) -> str:
        """"name [unit]" as in the CSV header."""
        return f"{name} [{self.units[name]}]"

    def to_csv(self, path: str) -> None:
        """Writes the columns as CSV with the same header as timeseries.csv."""
        header = ",".join(["t [s]"] + [self.label(n) for n in self.series])
        data = _np.column_stack([self.time] + [self.series[n] for n in self.series])
        _np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")

    def __repr__(self) -> str:
        state = "ok" if self.ok else self.failure
        return f"<kosmodyn.Run {len(self.time)} rows x {len(self.series)} signals, t_end={self.t_end:g} s, {state}>"


class Scenario:
    """A checked scenario: its YAML text and the loaded, validated result.

    Build one with Scenario.from_file(path) or Scenario.from_string(text). Every change goes
    through set(), which writes the value into the YAML text and checks the whole scenario
    again with the same loader as `kosmodyn run`; a bad value raises ScenarioError and leaves
    the scenario as it was.
    """

    def __init__(self, handle: "_kosmodyn._Scenario"):
        self._h = handle

    @classmethod
    def from_file(cls, path: "str | os.PathLike[str]", registry: Optional[Registry] = None) -> "Scenario":
        """Loads and checks a scenario file. Messages name the file as given."""
        return cls(_kosmodyn._Scenario.from_file(_os.fspath(path), registry))

    @classmethod
    def from_string(cls, text: str, name: str = "<string>", registry: Optional[Registry] = None) -> "Scenario":
        """Loads and checks a scenario from YAML text; `name` stands for the file in messages."""
        return cls(_kosmodyn._Scenario(text, name, registry))

    def set(self, path: str, value: Any) -> "Scenario":
        """Sets the value at a key path ("run.t_final", "satellites[1].mass") and re-checks.

        `value` may be a str with a unit ("100 s", "10 deg/s"), a number (SI), a bool, a list
        (vectors: [0.1, 0, 0] or ["1 deg/s", 0, 0]) or a dict ({"value": 10, "unit": "deg"}).
        Returns self, so calls chain. Raises ScenarioError for a bad value or path.
        """
        self._h.set(path, value)
        return self

    def get(self, path: str) -> Any:
        """The value at a key path as written in the YAML (numbers as numbers, "100 s" as str),
        or None when the key is absent (the default applies)."""
        return self._h.get(path)

    def copy(self) -> "Scenario":
        """An independent scenario with the same text."""
        return Scenario(_kosmodyn._Scenario(self._h.yaml, self._h.file, self._h.registry))

    def run(self) -> Run:
        """Runs the scenario from its initial state (a fresh system each call) in memory."""
        return Run(self._h.run())

    @property
    def yaml(self) -> str:
        """The current YAML text (with every set() applied)."""
        return self._h.yaml

    def save(self, path: "str | os.PathLike[str]") -> None:
        """Writes the current YAML text, e.g. for `kosmodyn run`."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self._h.yaml)

    @property
    def file(self) -> str:
        return self._h.file

    @property
    def name(self) -> str:
        return self._h.name

    @property
    def kind(self) -> str:
        return self._h.kind

    @property
    def description(self) -> str:
        return self._h.description

    @property
    def t_final(self) -> float:
        """End time of the run [s]."""
        return self._h.t_final

    @property
    def output_interval(self) -> float:
        """Output grid spacing [s]."""
        return self._h.output_interval

    @property
    def integrator(self) -> str:
        return self._h.integrator

    @property
    def signals(self) -> List[Tuple[str, str]]:
        """(name, unit) of every recorded signal."""
        return self._h.signals

    def __repr__(self) -> str:
        return f"<kosmodyn.Scenario {self.name!r} kind={self.kind} from {self.file}>"


class MonteCarlo:
    """The result of a Monte Carlo campaign run in memory (kosmodyn.monte_carlo).

    Attributes:
        rows: one dict per run, by index: {"index", "status" (ok | failed | error), "success",
            "reason", "reason_class", "parameters" (the drawn values), "metrics", ...}, as in
            runs.jsonl.
        aggregate: success rate with its Wilson 95 % interval, counts by status and by reason
            class (docs/montecarlo.md), and
            percentiles of every metric, as in aggregate.json.
        seed, runs, file, sha256: the campaign's identity.
    """

    def __init__(self, data: Dict[str, Any]):
        self.rows: List[Dict[str, Any]] = data["rows"]
        self.aggregate: Dict[str, Any] = data["aggregate"]
        self.seed: int = data["seed"]
        self.runs: int = data["runs"]
        self.file: str = data["file"]
        self.sha256: str = data["sha256"]

    def metric(self, name: str) -> _np.ndarray:
        """One metric of every run, by index (NaN where a run has none)."""
        return _np.array([r.get("metrics", {}).get(name, _np.nan) for r in self.rows], dtype=float)

    def parameter(self, name: str) -> _np.ndarray:
        """One drawn parameter of every run, by index (NaN where absent); vectors as rows."""
        vals = [r.get("parameters", {}).get(name) for r in self.rows]
        width = next((len(v) for v in vals if isinstance(v, list)), None)
        if width is None:
            return _np.array([_np.nan if v is None else v for v in vals], dtype=float)
        return _np.array([[_np.nan] * width if v is None else v for v in vals], dtype=float)

    @property
    def success(self) -> _np.ndarray:
        return _np.array([bool(r.get("success", False)) for r in self.rows])

    def to_campaign_csv(self, path: "str | os.PathLike[str]") -> None:
        """Writes the rows as the campaign.csv that `kosmodyn report DIR` reads (docs/report.md,
        "Monte Carlo campaigns"): header run,<parameters>,success,<metrics>, vector parameters
        as name[0], name[1], ...; numbers with 17 significant digits, empty where missing."""
        def flat(d: Dict[str, Any]) -> Dict[str, Any]:
            out: Dict[str, Any] = {}
            for k, v in d.items():
                if isinstance(v, list):
                    out.update({f"{k}[{i}]": x for i, x in enumerate(v)})
                elif isinstance(v, (int, float)) and not isinstance(v, bool):
                    out[k] = v
            return out
        params = [flat(r.get("parameters", {})) for r in self.rows]
        metrics = [flat(r.get("metrics", {})) for r in self.rows]
        p_cols = sorted({k for p in params for k in p})
        m_cols = sorted({k for m in metrics for k in m})
        cell = lambda v: "" if v is None else format(float(v), ".17g")
        with open(path, "w", encoding="utf-8") as f:
            f.write(",".join(["run", *p_cols, "success", *m_cols]) + "\n")
            for r, p, m in zip(self.rows, params, metrics):
                f.write(",".join([str(r["index"]), *(cell(p.get(k)) for k in p_cols),
                                  "1" if r.get("success") else "0", *(cell(m.get(k)) for k in m_cols)]) + "\n")

    def __repr__(self) -> str:
        return f"<kosmodyn.MonteCarlo {self.runs} runs, seed {self.seed}, {int(self.success.sum())} successful>"


def monte_carlo(path: "str | os.PathLike[str]", runs: Optional[int] = None, threads: int = 1,
                seed: Optional[int] = None) -> MonteCarlo:
    """Runs the Monte Carlo campaign of a scenario file of any kind (its `montecarlo:`
    section; `runs` and `seed` override it) on `threads` C++ threads, without files.
    Run i's draws depend only on (seed, i): the rows are the same for any thread count and
    the same as `kosmodyn montecarlo`'s runs.jsonl rows."""
    return MonteCarlo(_kosmodyn._monte_carlo(_os.fspath(path), runs, threads, seed))


def monte_carlo_run(path: "str | os.PathLike[str]", index: int, seed: Optional[int] = None) -> Run:
    """Run `index` of the campaign again (same draws) with its full time series in memory.
    run.summary holds {"row": the campaign row, "scenario": {...}}."""
    d = _kosmodyn._monte_carlo_rerun(_os.fspath(path), index, seed)
    row = d["row"]
    return Run({
        "ok": row.get("status") == "ok",
        "failure": "" if row.get("status") == "ok" else str(row.get("reason", "")),
        "t_end_s": float(d["time"][-1]) if len(d["time"]) else 0.0,
        "time": d["time"], "series": d["series"], "units": d["units"], "reasons": d["reasons"],
        "events": [],
        "summary": {"row": row, "scenario": {"name": d["name"], "kind": d["kind"], "file": _os.fspath(path)}},
    })


__all__ += ["MonteCarlo", "monte_carlo", "monte_carlo_run"]

from .envelope import axis_set, axis_set_names, envelope, envelope_svg, write_envelope_svg  # noqa: E402

__all__ += ["axis_set", "axis_set_names", "envelope", "envelope_svg", "write_envelope_svg"]
