"""One run from Python against the CLI's: samples bit for bit, the summary, the events; scenarios,
their errors and their pickling."""

import json
import math
import pickle

import numpy as np
import pytest

import hydroservo as hs
from conftest import read_cli_csv, same_bits, without_wall_time


@pytest.mark.parametrize("preset,extra", [("default", {}), ("fig06", {}), ("default", {"friction_model": "stribeck"}),
                                          ("default", {"friction_model": "lugre", "coulomb": 0.1})])
def test_samples_and_summary_equal_the_clis(cli, tmp_path, preset, extra):
    s = hs.Scenario.preset(preset).with_params(**extra).with_run(cycles=2)
    sets = [a for k, v in extra.items() for a in ("--set", "%s=%s" % (k, v))]
    code, out, err = cli("--preset", preset, *sets, "--cycles", 2, "--csv", tmp_path / "run.csv",
                         "--summary", tmp_path / "summary.json")
    assert code == 0, err
    r = hs.run(s)
    assert r.ok and r.status == "ok" and r.message == ""
    csv = read_cli_csv(tmp_path / "run.csv")
    assert list(csv.columns) == list(r.samples.dtype.names)
    assert len(csv) == len(r.samples)
    for name in csv.columns:
        assert same_bits(csv[name].to_numpy(), r.samples[name]), name
    cli_summary = json.loads((tmp_path / "summary.json").read_text())
    assert without_wall_time(r.summary) == without_wall_time(cli_summary)
    # The DataFrame form holds the same numbers.
    df = r.to_pandas()
    assert list(df.columns) == list(csv.columns) and same_bits(df["p1"], csv["p1"])


def test_events_are_the_runs_transitions():
    r = hs.run("default")
    ev = r.events
    counts = {k: int(np.sum(ev["kind"] == k)) for k in set(ev["kind"])}
    for kind, n in r.summary["events"].items():
        assert counts.get(kind, 0) == n, kind
    assert list(ev["t"]) == sorted(ev["t"])
    # Each kind is numbered from 1, as the GUI's seek (breakaway:3) counts them.
    for kind in counts:
        assert list(ev["index"][ev["kind"] == kind]) == list(range(1, counts[kind] + 1))
    # At a breakaway the load is at rest and |F_d| = f_s (docs/model.md (3.4)): p1 - p2 - K y = +-f_s.
    p = r.scenario.params
    b = ev[ev["kind"] == "breakaway"]
    assert len(b) > 0 and np.all(b["v"] == 0)
    fd = b["p1"] - b["p2"] - p["spring"] * b["y"]
    assert np.allclose(np.abs(fd), p["stiction"], rtol=1e-9, atol=1e-12)


def test_a_run_over_its_work_cap_returns_what_it_did():
    full = hs.run("default")
    capped = hs.run("default", max_steps=200)
    assert capped.status == "failed" and not capped.ok
    assert "more than 200 step attempts for the run" in capped.message
    assert "last good state at t = " in capped.message
    n = len(capped.samples)
    assert 0 < n < len(full.samples)
    for name in full.samples.dtype.names:
        assert same_bits(capped.samples[name], full.samples[name][:n]), name


def test_run_length_and_step_overrides():
    r = hs.run("default", duration=10, output_step=0.5)
    assert len(r.samples) == 21 and r.samples["t"][-1] == 10
    assert hs.run("default", cycles=1).scenario.duration == pytest.approx(2 * np.pi / 0.2)
    with pytest.raises(ValueError, match="duration and cycles exclude each other"):
        hs.run("default", duration=1, cycles=1)
    with pytest.raises(ValueError, match=r"gives more than 5e\+06 samples"):
        hs.run("default", duration=1e6, output_step=1e-3)


def test_bad_parameters_name_key_value_and_range():
    s = hs.Scenario.preset("default")
    with pytest.raises(ValueError, match=r"coulomb.*\[0, 1\].*5"):
        s.with_params(coulomb=5)
    with pytest.raises(ValueError, match="unknown parameter 'colomb'"):
        s.with_params(colomb=0.1)
    with pytest.raises(ValueError, match="stiction must be >= coulomb"):
        s.with_params(coulomb=0.5, stiction=0.1)
    with pytest.raises(ValueError, match="input"):
        s.with_params(input="triangle")
    with pytest.raises(ValueError, match="not a bool"):
        s.with_params(mass=True)
    with pytest.raises(ValueError, match="mass = -1"):
        s.with_physical(mass=-1)
    with pytest.raises(ValueError, match="unknown physical key"):
        s.with_physical(weight=1)
    with pytest.raises(ValueError, match="no such scenario file"):
        hs.Scenario.from_file("/nonexistent/x.json")
    with pytest.raises(ValueError, match="nosuch"):
        hs.Scenario.preset("nosuch")
    with pytest.raises(ValueError):
        hs.Scenario.from_dict({"parameters": {"mass": "heavy"}})
    # Nothing was changed by the refused edits.
    assert s == hs.Scenario.preset("default")


def test_physical_edits_match_the_clis(cli, tmp_path):
    s = hs.Scenario.preset("default").with_physical(mass=12.5, supply_pressure=1.2e7)
    code, out, err = cli("--set-physical", "mass=12.5", "--set-physical", "supply_pressure=1.2e7", "--cycles", 0.1,
                         "--csv", "/dev/null", "--summary", "-")
    assert code == 0, err
    cli_params = json.loads(out)["parameters"]
    for k, v in s.params.items():
        assert cli_params[k] == v, k
    assert s.physical["mass"] == pytest.approx(12.5, rel=1e-12)
    assert s.physical["supply_pressure"] == 1.2e7


def test_scenarios_are_values_and_pickle(tmp_path):
    s = hs.Scenario.preset("fig07").with_params(coulomb=0.1, input="step")
    assert s.params["input"] == "step" and s.params["coulomb"] == 0.1
    assert hs.Scenario.from_dict(s.to_dict()) == s
    assert pickle.loads(pickle.dumps(s)) == s
    s.save(tmp_path / "s.json")
    assert hs.Scenario.from_file(tmp_path / "s.json") == s
    with pytest.raises(AttributeError):
        s.name = "x"
    assert s.family[0] == "mass" and len(s.family[1]) > 1
    r = hs.run(s, cycles=0.5)
    back = pickle.loads(pickle.dumps(r))
    assert back.scenario == r.scenario and back.summary == r.summary and back.status == r.status
    assert np.array_equal(back.samples, r.samples) and np.array_equal(back.events, r.events)


def test_listings():
    names = [p[0] for p in hs.presets()]
    assert "default" in names and "fig06" in names
    keys = {p["key"]: p for p in hs.parameters()}
    assert keys["coulomb"]["minimum"] == 0 and keys["input"]["choices"] == ["sine", "step", "measured"]
    assert "mass" in [k[0] for k in hs.physical_keys()]


def test_frequency_response_equals_the_clis(cli, tmp_path):
    code, out, err = cli("freqresp", "--omega-from", 0.5, "--omega-to", 2, "--points", 3, "--max-cycles", 30,
                         "--csv", tmp_path / "fr.csv")
    assert code == 0, err
    cli_table = read_cli_csv(tmp_path / "fr.csv")
    table = hs.frequency_response("default", 0.5, 2, points=3, max_cycles=30)
    assert list(table.columns) == list(cli_table.columns)
    for c in table.columns:
        assert same_bits(table[c], cli_table[c]), c


def test_fit_equals_the_clis(cli, tmp_path):
    truth = hs.run(hs.Scenario.preset("default").with_params(coulomb=0.12, stiction=0.24), cycles=1)
    record = tmp_path / "rig.csv"
    truth.to_pandas()[["t", "y", "v"]].to_csv(record, index=False)
    args = dict(keys=["coulomb"], bounds={"coulomb": (0.01, 0.2)}, global_search="none", max_evaluations=40)
    f = hs.fit("default", record, **args)
    code, out, err = cli("fit", "--measured", record, "--fit", "coulomb", "--bounds", "coulomb=0.01:0.2",
                         "--global", "none", "--max-evaluations", 40, "--summary", tmp_path / "fit.json")
    assert code == 0, err
    cli_fit = json.loads((tmp_path / "fit.json").read_text())["fit"]
    assert f.parameters["coulomb"] == cli_fit["parameters"]["coulomb"]["value"]
    assert f.summary["fit"]["cost"] == cli_fit["cost"]
    assert f.fitted.params["coulomb"] == f.parameters["coulomb"]
    assert abs(f.parameters["coulomb"] - 0.12) < 0.01


@pytest.mark.parametrize("call", ["run", "batch"])
def test_ctrl_c_stops_a_long_call(call):
    """SIGINT while the C++ works: the call stops at once and raises KeyboardInterrupt (the run's
    watch and the batch's tick look for a signal every 0.1 s). Without that, the interrupt would
    only be raised after the whole call: the test compares the time to the interrupt with the
    time a twentieth of the work takes, measured here (a ratio, not a fixed bound)."""
    import os
    import signal
    import threading
    import time
    base = hs.Scenario.preset("default")
    t = time.perf_counter()
    hs.run(base.with_run(duration=5e4, output_step=1.0))
    twentieth = time.perf_counter() - t
    long_run = base.with_run(duration=1e6, output_step=1.0)
    timer = threading.Timer(twentieth, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            if call == "run":
                hs.run(long_run)
            else:
                hs.batch([long_run, long_run], threads=1)
    finally:
        timer.cancel()
    # The whole call: 20 (run) or 40 (batch) twentieths; stopped after about 1 plus 0.1 s.
    assert time.perf_counter() - start < 10 * twentieth + 0.5


def test_single_rod_cylinder_and_datasheet_valve(cli):
    # The industrial preset: 50/28 mm bore/rod (alpha = 1 - (28/50)^2), a valve rated 40 l/min at 70 bar.
    s = hs.Scenario.preset("industrial")
    assert s.params["area_ratio"] == pytest.approx(1 - (28 / 50) ** 2, rel=1e-12)
    assert s.physical["rated_flow"] == pytest.approx(40 / 6e4, rel=1e-12)
    r = hs.run(s, cycles=0.5)
    assert r.summary["scales"]["orifice_coefficient_m2_per_s_sqrt_Pa"] == pytest.approx(
        (40 / 6e4) / (0.5e-3 * (35e5) ** 0.5), rel=1e-12)
    assert r.summary["events"]["stick"] > 10
    # The same edits as the CLI's --set-physical, bit for bit.
    e = hs.Scenario.preset("default").with_physical(bore_diameter=0.05, rod_diameter=0.028)
    code, out, err = cli("--set-physical", "bore_diameter=0.05", "--set-physical", "rod_diameter=0.028",
                         "--cycles", 0.1, "--csv", "/dev/null", "--summary", "-")
    assert code == 0, err
    assert json.loads(out)["parameters"]["area_ratio"] == e.params["area_ratio"]
    assert e.with_params(area_ratio=1).params["area_ratio"] == 1


def test_valve_lag_is_a_parameter_and_a_physical_key():
    # The spool's lag (docs/model.md section 13.6): off by default, a choice and numbers like any
    # parameter. Over the first quarter period of the sine the lagged spool trails its command.
    s = hs.Scenario.preset("default")
    assert s.params["valve_dynamics"] == "ideal"
    lagged = s.with_params(valve_dynamics="first_order", valve_time_constant=0.5)
    r = hs.run(lagged, cycles=0.25)
    assert 0 < r.samples["z"][-1] < r.samples["u"][-1]
    ideal = hs.run(s, cycles=0.25)
    assert ideal.samples["z"][-1] == ideal.samples["u"][-1]
    # In SI by its bandwidth in Hz: tau_v = 1 / (2 pi f_v T_c).
    tc = ideal.summary["scales"]["time_s"]
    e = s.with_physical(valve_bandwidth=100.0)
    assert e.params["valve_time_constant"] == pytest.approx(1 / (2 * math.pi * 100.0 * tc), rel=1e-9)
