"""hydroservo.batch: rows equal the single runs (and the CLI's batch table), in order, whatever the
threads; refused and failed rows; the GIL released while the C++ pool works; a progress callback
that raises stops the batch."""

import threading

import numpy as np
import pandas as pd
import pytest

import hydroservo as hs
from conftest import read_cli_csv, same_bits

OVERRIDES = [{"coulomb": 0.05 * k, "stiction": 0.08 * k, "friction_model": m}
             for k in range(1, 7) for m in ("coulomb", "stribeck")]


def analysis_cells(summary):
    """The summary JSON's analysis as flat dotted keys (the batch's column names)."""
    out = {}

    def walk(prefix, d):
        for k, v in d.items():
            if isinstance(v, dict):
                walk(prefix + k + ".", v)
            else:
                out[prefix + k] = v
    walk("", summary["analysis"])
    return out


def test_rows_equal_single_runs_in_input_order():
    base = hs.Scenario.preset("default").with_run(cycles=2)
    df = hs.batch(OVERRIDES, base=base, threads=2)
    assert len(df) == len(OVERRIDES)
    assert list(df.columns[:3]) == ["coulomb", "stiction", "friction_model"]
    for i, o in enumerate(OVERRIDES):
        row = df.iloc[i]
        assert row["coulomb"] == o["coulomb"] and row["friction_model"] == o["friction_model"]
        single = hs.run(base.with_params(**o))
        assert row["status"] == "ok" and row["message"] == ""
        for key, value in analysis_cells(single.summary).items():
            assert same_bits(float(row[key]), float(value)), (i, key)
        assert row["samples"] == len(single.samples)
        for kind, n in single.summary["events"].items():
            assert row["events." + kind] == n
        assert row["counters.accepted_steps"] == single.summary["counters"]["accepted_steps"]


def test_threads_do_not_change_a_cell():
    base = hs.Scenario.preset("default").with_run(cycles=1.5)
    one = hs.batch(OVERRIDES, base=base, threads=1)
    two = hs.batch(OVERRIDES, base=base, threads=2)
    pd.testing.assert_frame_equal(one, two)
    # The same runs as a list of scenarios give the same summary columns.
    scenarios = [base.with_params(**o) for o in OVERRIDES]
    listed = hs.batch(scenarios)
    assert list(listed["scenario"]) == [s.name for s in scenarios]
    pd.testing.assert_frame_equal(listed.iloc[:, 1:], one.iloc[:, 3:])
    # A DataFrame and a dict of columns are the same table.
    frame = pd.DataFrame(OVERRIDES)
    pd.testing.assert_frame_equal(hs.batch(frame, base=base), one)
    cols = {k: [o[k] for o in OVERRIDES] for k in OVERRIDES[0]}
    pd.testing.assert_frame_equal(hs.batch(cols, base=base), one)


def test_equals_the_clis_batch_table(cli, tmp_path):
    rows = tmp_path / "rows.csv"
    pd.DataFrame(OVERRIDES).to_csv(rows, index=False)
    code, out, err = cli("batch", "--overrides", rows, "--cycles", 1.5, "--csv", tmp_path / "out.csv")
    assert code == 0, err
    table = read_cli_csv(tmp_path / "out.csv")
    df = hs.batch(OVERRIDES, base=hs.Scenario.preset("default").with_run(cycles=1.5))
    assert list(table.columns) == list(df.columns)
    for c in df.columns:
        if df[c].dtype == object:
            assert list(df[c].fillna("")) == list(table[c].fillna("")), c
        else:
            assert same_bits(df[c].astype("float64"), table[c].astype("float64")), c


def test_refused_and_failed_rows_keep_their_message():
    rows = [{"coulomb": 0.1, "stiction": 0.2}, {"coulomb": 0.5, "stiction": 0.1}, {"coulomb": "x", "stiction": 0.2},
            {"coulomb": 0.2, "stiction": 0.3}]
    df = hs.batch(rows, base="default")
    assert list(df["status"]) == ["ok", "refused", "refused", "ok"]
    assert df["message"][1].startswith("row 2: stiction must be >= coulomb")
    assert "row 3: coulomb = x" in df["message"][2]
    assert np.isnan(df["stuck_fraction"][1]) and pd.isna(df["stick_phases"][1])
    capped = hs.batch(rows, base="default", max_steps=150)
    assert capped["status"][0] == "failed" and "more than 150 step attempts" in capped["message"][0]
    assert capped["time"][0] < capped["duration"][0]
    with pytest.raises(ValueError, match="column 1 'colomb': unknown key"):
        hs.batch([{"colomb": 1}])
    with pytest.raises(ValueError, match="every row names the same keys"):
        hs.batch([{"mass": 1}, {"coulomb": 0.1}])


def test_the_gil_is_released_while_the_pool_works():
    """A Python thread counts while the batch runs: between two progress calls (each with the
    GIL, the C++ work between them without) the count goes on."""
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1
    seen = []
    t = threading.Thread(target=counter)
    t.start()
    try:
        hs.batch([{"mass": 1 + k / 100} for k in range(16)], base=hs.Scenario.preset("default").with_run(cycles=40),
                 threads=1, progress=lambda done, total: seen.append(count[0]))
    finally:
        stop.set()
        t.join()
    # Progress comes as runs end (several may end between two looks): at least a few calls, and
    # the other thread counted on between them, which it cannot while this thread holds the GIL.
    assert len(seen) >= 3, seen
    advanced = sum(1 for a, b in zip(seen, seen[1:]) if b > a)
    assert advanced >= 2 and seen[-1] - seen[0] > 1000, seen


def test_a_raising_progress_callback_stops_the_batch():
    calls = []

    def progress(done, total):
        calls.append(done)
        if done >= 2:
            raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        hs.batch([{"mass": 1 + k / 10} for k in range(60)], base=hs.Scenario.preset("default").with_run(cycles=3),
                 threads=2, progress=progress)
    assert calls and max(calls) < 60
