"""kosmodyn.monte_carlo and kosmodyn.monte_carlo_run: campaigns in memory (tether_spatial, spacecraft).

The campaign is scenarios/paper/fig5_montecarlo.yaml with only two runs (each a full
2500 s spatial deployment), so the module takes seconds.
"""
import os

import numpy as np
import pytest

import kosmodyn


@pytest.fixture(scope="module")
def campaign_path():
    source_dir = os.environ.get("KOSMODYN_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
    return os.path.join(source_dir, "scenarios", "paper", "fig5_montecarlo.yaml")


@pytest.fixture(scope="module")
def one_thread(campaign_path):
    return kosmodyn.monte_carlo(campaign_path, runs=2, threads=1)


def without_timing(row):
    """A row without its wall-clock entries (the only thing that may differ between runs)."""
    out = {k: v for k, v in row.items() if k != "timing"}
    out["metrics"] = {k: v for k, v in row.get("metrics", {}).items() if "wall_time" not in k}
    return out


def test_campaign_rows_do_not_depend_on_threads(campaign_path, one_thread):
    two = kosmodyn.monte_carlo(campaign_path, runs=2, threads=2)
    assert [r["index"] for r in one_thread.rows] == [0, 1]
    assert [r["index"] for r in two.rows] == [0, 1]
    assert [without_timing(r) for r in one_thread.rows] == [without_timing(r) for r in two.rows]
    assert one_thread.runs == 2 and one_thread.seed == 20220128  # the file's seed
    assert one_thread.aggregate == two.aggregate
    assert one_thread.metric("final_length_error_m").shape == (2,)
    # Different runs draw different values; a different seed draws different values for run 0.
    assert one_thread.rows[0]["parameters"] != one_thread.rows[1]["parameters"]
    other_seed = kosmodyn.monte_carlo(campaign_path, runs=1, seed=one_thread.seed + 1)
    assert other_seed.seed == one_thread.seed + 1
    assert other_seed.rows[0]["parameters"] != one_thread.rows[0]["parameters"]


def test_aggregate_counts_the_rows(one_thread):
    ok = int(one_thread.success.sum())
    assert one_thread.aggregate["runs"] == 2
    assert one_thread.aggregate["successes"] == ok
    assert one_thread.aggregate["success_rate"] == pytest.approx(ok / 2, abs=1e-15)
    lo, hi = one_thread.aggregate["success_rate_wilson95"]
    assert 0.0 <= lo <= ok / 2 <= hi <= 1.0
    # hub.cm_offset is drawn uniform in [-0.05, 0.05] x [-0.05, 0.05] x [-0.02, 0.02] m (mode add)
    # around the nominal [0.2, 0, 0] m of the file.
    cm = one_thread.parameter("hub.cm_offset")
    assert cm.shape == (2, 3)
    assert np.all(np.abs(cm - [0.2, 0.0, 0.0]) <= [0.05, 0.05, 0.02])


def test_rerun_gives_the_rows_time_series(campaign_path, one_thread):
    """Run 1 again with its full time series: its row is the campaign's row, and the row's
    metrics follow from the arrays (final length error = max_k |L_k - l_end| at the end,
    with l_end the nominal length at the end; final speed error = max_k |d_dot_k| at the end)."""
    run = kosmodyn.monte_carlo_run(campaign_path, 1)
    row = one_thread.rows[1]
    assert without_timing(run.summary["row"]) == without_timing(row)
    assert run.ok == (row["status"] == "ok")
    ks = (1, 2, 3)
    length_error = max(abs(run[f"tether{k}.L"][-1] - run["nominal.l"][-1]) for k in ks)
    speed_error = max(abs(run[f"tether{k}.d_dot"][-1]) for k in ks)
    assert length_error == pytest.approx(row["metrics"]["final_length_error_m"], rel=1e-12, abs=1e-12)
    assert speed_error == pytest.approx(row["metrics"]["final_speed_error_mps"], rel=1e-12, abs=1e-15)
    assert run.time[-1] == pytest.approx(row["metrics"]["t_end_s"], abs=1e-9)
    assert np.all(np.diff(run.time) >= 0) and run.time[-1] > 0
    assert run.reasons[0] == "initial"


def test_campaign_errors(campaign_path, source_dir):
    with pytest.raises(ValueError, match=r"runs must be in \[1, 1000000\], got 0"):
        kosmodyn.monte_carlo(campaign_path, runs=0)
    with pytest.raises(ValueError, match=r"seed must be in \[0, 9223372036854775807\], got -1"):
        kosmodyn.monte_carlo(campaign_path, runs=1, seed=-1)
    # Issue 19: no MemoryError for a huge count, no TypeError from the binding's conversion,
    # and no silently accepted thread count of 0.
    with pytest.raises(ValueError, match=r"runs must be in \[1, 1000000\], got 1099511627776"):
        kosmodyn.monte_carlo(campaign_path, runs=2**40)
    with pytest.raises(ValueError, match=r"runs must be in \[1, 1000000\], got 1180591620717411303424"):
        kosmodyn.monte_carlo(campaign_path, runs=2**70)
    with pytest.raises(ValueError, match=r"threads must be in \[1, 256\], got 0"):
        kosmodyn.monte_carlo(campaign_path, runs=1, threads=0)
    with pytest.raises(TypeError, match=r"threads must be an int"):
        kosmodyn.monte_carlo(campaign_path, runs=1, threads=1.5)
    with pytest.raises(ValueError, match=r"index must be in \[0, 99\]"):
        kosmodyn.monte_carlo_run(campaign_path, 100)
    with pytest.raises(kosmodyn.ScenarioError, match=r"montecarlo:` section"):  # a file without a campaign
        kosmodyn.monte_carlo(os.path.join(source_dir, "scenarios", "paper", "fig3_nominal.yaml"))


def test_campaign_csv_holds_the_rows(one_thread, tmp_path):
    """campaign.csv (the report's campaign input) read back gives every row's index, drawn
    parameters, verdict and metrics to the last digit."""
    import csv
    path = tmp_path / "campaign.csv"
    one_thread.to_campaign_csv(path)
    with open(path, newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == 2
    header = list(table[0].keys())
    assert header[0] == "run" and "success" in header
    assert header.index("hub.cm_offset[2]") < header.index("success") < header.index("final_length_error_m")
    for r, t in zip(one_thread.rows, table):
        assert int(t["run"]) == r["index"]
        assert t["success"] == ("1" if r["success"] else "0")
        assert [float(t[f"hub.cm_offset[{i}]"]) for i in range(3)] == r["parameters"]["hub.cm_offset"]
        assert float(t["final_length_error_m"]) == r["metrics"]["final_length_error_m"]


def test_a_spacecraft_campaign_runs_in_memory_and_replays_a_run():
    # Every kind goes through the same campaign as `kosmodyn montecarlo` (scenario/campaign.hpp):
    # the wheel-hold campaign of scenarios/acs/, its rows independent of the thread count, and run 2
    # replayed alone with its time series gives the campaign's row for run 2.
    source_dir = os.environ.get("KOSMODYN_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
    path = os.path.join(source_dir, "scenarios", "acs", "mc_wheel_hold.yaml")
    one = kosmodyn.monte_carlo(path, runs=4, threads=1)
    two = kosmodyn.monte_carlo(path, runs=4, threads=2)
    assert [without_timing(r) for r in one.rows] == [without_timing(r) for r in two.rows]
    assert all(isinstance(r["success"], bool) for r in one.rows)
    assert len({repr(r["parameters"]) for r in one.rows}) == 4  # every run draws its own values
    run = kosmodyn.monte_carlo_run(path, 2)
    assert without_timing(run.summary["row"]) == without_timing(one.rows[2])
    assert run.summary["scenario"]["kind"] == "spacecraft"
    assert len(run.time) > 10 and "truth.w_B.x" in run.series
