"""hydroservo.map: the regime map of hydroservo-cli map, bit for bit (locally and over a Dask
cluster), its points equal to single runs, its refusals with the CLI's messages, Ctrl+C between
rounds, the analytic overlay against the CLI's --overlay file."""

import signal

import numpy as np
import pandas as pd
import pytest

import hydroservo as hs
from conftest import read_cli_csv, same_bits

STICK_SLIP = dict(scenario="map-stick-slip", x="stiction=0.18:0.6", y="omega=0.05:2:log", n=5, refine=1, cycles=3)

# (CLI arguments, hydroservo.map's): the two classes of the stick-slip map; the hunting map refined
# on a metric too (hunting, settled, cavitating); a physical axis on one thread; refused points
# (coulomb above stiction: empty metric cells, a quoted message with commas).
CASES = {
    "stick-slip": (["--preset", "map-stick-slip", "--x", "stiction=0.18:0.6", "--y", "omega=0.05:2:log", "--n", 5,
                    "--refine", 1, "--cycles", 3],
                   STICK_SLIP),
    "hunting-metric": (["--preset", "map-hunting", "--x", "feedback_gain=0.05:1.2", "--y", "stiction=0.18:0.6",
                        "--n", 5, "--refine", 1, "--metric", "stuck_fraction", "--tolerance", 0.05, "--threads", 2],
                       dict(scenario="map-hunting", x=("feedback_gain", 0.05, 1.2), y="stiction=0.18:0.6", n=5,
                            refine=1, metric="stuck_fraction", tolerance=0.05, threads=2)),
    "physical": (["--preset", "map-stick-slip", "--x", "physical.mass=1:40:log", "--y", "omega=0.05:2:log", "--n", 4,
                  "--refine", 1, "--cycles", 2, "--threads", 1],
                 dict(scenario="map-stick-slip", x=("physical.mass", 1, 40, "log"), y="omega=0.05:2:log", n=4,
                      refine=1, cycles=2, threads=1)),
    "refused-points": (["--preset", "map-stick-slip", "--x", "coulomb=0.1:0.3", "--y", "stiction=0.15:0.4", "--n", 4,
                        "--cycles", 2],
                       dict(scenario="map-stick-slip", x="coulomb=0.1:0.3", y="stiction=0.15:0.4", n=4, cycles=2)),
}


def call(kwargs, **more):
    kw = dict(kwargs, **more)
    return hs.map(kw.pop("scenario"), kw.pop("x"), kw.pop("y"), **kw)


def assert_same_table(df, table):
    """df (hydroservo.map's) and table (the CLI's CSV through pandas) hold the same cells, numbers
    bit for bit (an empty cell is NaN in both)."""
    assert list(df.columns) == list(table.columns)
    assert len(df) == len(table)
    for c in df.columns:
        if df[c].dtype == object:
            assert list(df[c]) == list(table[c].fillna("").astype(str)), c
        else:
            assert same_bits(df[c].astype("float64"), table[c].astype("float64")), c


@pytest.mark.parametrize("case", list(CASES))
def test_the_map_equals_the_clis_csv(cli, tmp_path, case):
    args, kwargs = CASES[case]
    code, out, err = cli("map", *args, "--csv", tmp_path / "map.csv")
    assert code == (3 if case == "refused-points" else 0), err
    table = read_cli_csv(tmp_path / "map.csv")
    df = call(kwargs)
    assert_same_table(df, table)
    finest = df.attrs["finest"]
    assert ("%d runs of the %d x %d finest grid" % (len(df), finest, finest)).encode() in out + err
    assert sum(df.attrs["runs_per_level"]) == len(df)
    assert list(df.groupby("level").size()) == df.attrs["runs_per_level"]
    if case == "refused-points":
        refused = df[df["status"] == "refused"]
        assert len(refused) == 4 and (refused["class"] == "none").all()
        assert refused["message"].str.startswith("stiction must be >= coulomb").all()
        assert refused["stuck_fraction"].isna().all() and refused["breakaways"].isna().all()
    else:
        assert (df["status"] == "ok").all() and (df["message"] == "").all()
        assert df["class"].nunique() >= 2   # a boundary to refine on
        assert df.attrs["runs_per_level"][1] > 0


def test_axes_as_tuples_threads_and_the_frame():
    text = call(STICK_SLIP, threads=1)
    assert list(text.columns) == (["stiction", "omega", "i", "j", "level", "status"] +
                                  [m for m, _ in hs.map_metrics()] + ["class", "message"])
    assert [m for m, _ in hs.map_metrics()] == ["stuck_fraction", "stick_phases_per_cycle", "breakaways",
                                                "hunting_amplitude", "end_stop_fraction", "cavitation_fraction",
                                                "late_stick_phases", "late_swing_trend"]
    tuples = call(STICK_SLIP, x=("stiction", 0.18, 0.6), y=("omega", 0.05, 2, "log"), threads=2)
    pd.testing.assert_frame_equal(text, tuples)
    # The scenario as a Scenario with its run length set, instead of a preset name and cycles=.
    scenario = hs.Scenario.preset("map-stick-slip").with_run(cycles=3)
    pd.testing.assert_frame_equal(text, hs.map(scenario, STICK_SLIP["x"], STICK_SLIP["y"], n=5, refine=1))
    # The coarse grid first (level 0, by j then i), each point once, on the finest grid's coordinates.
    assert text.attrs["finest"] == 9
    coarse = text[text["level"] == 0]
    assert len(coarse) == 25 and list(coarse.index) == list(range(25))
    assert list(zip(coarse["j"], coarse["i"])) == sorted(zip(coarse["j"], coarse["i"]))
    assert (coarse["i"] % 2 == 0).all() and not text.duplicated(["i", "j"]).any()
    assert text["i"].between(0, 8).all() and text["j"].between(0, 8).all()
    # Point (i, j) has the axis values at i / 8 and j / 8 (omega on a log scale).
    assert np.allclose(text["stiction"], 0.18 + text["i"] / 8 * (0.6 - 0.18), rtol=0, atol=1e-15)
    assert np.allclose(text["omega"], 0.05 * (2 / 0.05) ** (text["j"] / 8), rtol=1e-14)
    progress = []
    call(STICK_SLIP, progress=progress.append)
    assert progress == list(np.cumsum(text.attrs["runs_per_level"]))


def unmoved_slips(samples, atol, rtol):
    """The slips that did not move the load (docs/model.md 12.2): (b, k) pairs of the first sample
    of a slip and the stuck sample that ends it, y never farther than atol + rtol |y| from where it
    was stuck in between."""
    y, stuck = samples["y"], samples["stuck"].astype(bool)
    pairs, start, excursion = [], None, 0.0
    for k in range(1, len(y)):
        if stuck[k - 1] and not stuck[k]:
            start, excursion = k, 0.0
        if start is not None:
            excursion = max(excursion, abs(y[k] - y[start - 1]))
        if not stuck[k - 1] and stuck[k]:
            if start is not None and excursion <= atol + rtol * abs(y[start - 1]):
                pairs.append((start, k))
            start = None
    return pairs


def late_stick_phases(samples, unmoved=()):
    t = samples["t"]
    late = t[-1] - 0.25 * (t[-1] - t[0])
    stuck = samples["stuck"].astype(bool)
    ends = {k for _, k in unmoved}
    return sum(1 for k in range(1, len(t)) if t[k] >= late and stuck[k] and not stuck[k - 1] and k not in ends)


def end_stop_fraction(samples, window_from, window_to):
    at_stop, t = samples["at_stop"].astype(float), samples["t"]
    total = 0.0
    for k in range(1, len(t)):
        if t[k - 1] < window_from or t[k] > window_to:
            continue
        total += 0.5 * (at_stop[k - 1] + at_stop[k]) * (t[k] - t[k - 1])
    return total / (window_to - window_from)


@pytest.mark.parametrize("case", ["stick-slip", "hunting-metric"])
def test_a_map_point_is_the_single_run_of_its_parameters(case):
    """Every metric of a map point from the single run at its two values (hydroservo.run): from
    its summary's analysis and, for the late and end-stop measures, from its samples (docs/model.md
    12.2), bit for bit."""
    kwargs = CASES[case][1]
    df = call(kwargs)
    xkey, ykey = df.columns[:2]
    base = hs.Scenario.preset(kwargs["scenario"])
    if "cycles" in kwargs:
        base = base.with_run(cycles=kwargs["cycles"])
    # A few points of every class: its first, middle and last.
    rows = sorted({k for c in df["class"].unique() for g in [np.flatnonzero(df["class"] == c)]
                   for k in (g[0], g[len(g) // 2], g[-1])})
    picked = df.iloc[rows]
    for _, point in picked.iterrows():
        r = hs.run(base.with_params(**{xkey: point[xkey], ykey: point[ykey]}))
        a = r.summary["analysis"]
        step = r.scenario.params["input"] == "step"
        span = a["window_to"] - a["window_from"]
        assert r.ok and point["status"] == "ok"
        assert same_bits(point["stuck_fraction"], a["stuck_fraction"])
        # The analysis's stick phases and breakaways less the slips that did not move the load.
        t = r.samples["t"]
        inside = lambda k: a["window_from"] <= t[k] <= a["window_to"]
        unmoved = unmoved_slips(r.samples, r.scenario.params["atol"], r.scenario.params["rtol"])
        sticks = a["stick_phases"] - sum(1 for _, k in unmoved if inside(k - 1) and inside(k))
        breaks = a["breakaways"] - sum(1 for b, _ in unmoved if inside(b - 1) and inside(b))
        assert same_bits(point["stick_phases_per_cycle"], sticks if step else sticks / a["whole_cycles"])
        assert point["breakaways"] == breaks
        assert same_bits(point["cavitation_fraction"], a["cavitation_time"] / span)
        assert same_bits(point["end_stop_fraction"], end_stop_fraction(r.samples, a["window_from"], a["window_to"]))
        assert point["late_stick_phases"] == late_stick_phases(r.samples, unmoved)
        if step:
            y = r.samples["y"][r.samples["t"] >= r.samples["t"][-1] - 0.25 * (r.samples["t"][-1] - r.samples["t"][0])]
            assert same_bits(point["hunting_amplitude"], y.max() - y.min())
        else:
            assert point["hunting_amplitude"] == 0
    assert set(picked["class"]) == set(df["class"])


# (hydroservo.map's arguments, the CLI's, the option the message names): refused before anything
# runs, with the CLI's message.
REFUSALS = {
    "unknown key": (dict(x="stictio=0.18:0.6"), {"--x": "stictio=0.18:0.6"}, "--x"),
    "lo >= hi": (dict(x=("stiction", 0.6, 0.18)), {"--x": "stiction=0.6:0.18"}, "--x"),
    "log lo <= 0": (dict(y="omega=0:2:log"), {"--y": "omega=0:2:log"}, "--y"),
    "bad scale": (dict(y=("omega", 0.05, 2, "ln")), {"--y": "omega=0.05:2:ln"}, "--y"),
    "out of range": (dict(y="stiction=0.1:2"), {"--y": "stiction=0.1:2"}, "--y"),
    "a choice": (dict(x="input=0:1"), {"--x": "input=0:1"}, "--x"),
    "same keys": (dict(y="stiction=0.1:0.5"), {"--y": "stiction=0.1:0.5"}, "--x and --y"),
    "unknown metric": (dict(metric="stuck"), {"--metric": "stuck"}, "--metric"),
    "tolerance without metric": (dict(tolerance=0.2), {"--tolerance": 0.2}, "--tolerance"),
    "negative tolerance": (dict(metric="breakaways", tolerance=-1), {"--metric": "breakaways", "--tolerance": -1},
                           "--tolerance"),
    "too fine": (dict(n=1025, refine=7), {"--n": 1025, "--refine": 7}, "--n 1025 with --refine 7"),
}


@pytest.mark.parametrize("case", list(REFUSALS))
def test_refusals_carry_the_clis_message(cli, tmp_path, case):
    given, args, option = REFUSALS[case]
    options = {"--x": STICK_SLIP["x"], "--y": STICK_SLIP["y"], **args}
    code, out, err = cli("map", "--preset", "map-stick-slip", *["%s=%s" % kv for kv in options.items()],
                         "--csv", tmp_path / "map.csv")
    assert code == 2, err
    message = err.decode().strip().removeprefix("hydroservo-cli: ")
    with pytest.raises(ValueError) as e:
        call(STICK_SLIP, **given)
    assert str(e.value) == message
    assert str(e.value).startswith(option)
    assert not (tmp_path / "map.csv").exists()


def test_refusals_of_the_python_arguments():
    # n and refine are checked by checkMapOptions (the CLI's own range check of the text words them
    # slightly differently), as whole numbers first.
    for given, start in [(dict(n=1), "--n 1: expected a whole number in [2, 1025]"),
                         (dict(refine=13), "--refine 13: expected a whole number in [0, 12]"),
                         (dict(refine=-1), "--refine -1: expected"), (dict(n=2.5), "--n 2.5: expected a whole number"),
                         (dict(n=True), "--n True: expected a whole number"),
                         (dict(x=("stiction", "a", 1)), "--x ('stiction', 'a', 1): LO and HI must be numbers"),
                         (dict(threads=0), "threads 0: expected a whole number >= 1"),
                         (dict(chunk_size=4), "chunk_size applies to a map with client=")]:
        with pytest.raises(ValueError) as e:
            call(STICK_SLIP, **given)
        assert str(e.value).startswith(start), (given, str(e.value))
    with pytest.raises(TypeError, match="--y: expected 'KEY=LO:HI"):
        call(STICK_SLIP, y=0.5)


def test_an_exception_between_rounds_stops_the_map():
    """Ctrl+C (a SIGINT taken while the progress callback runs after the first round) or an
    exception of the callback: the map raises it, and no round runs after it (the callback is not
    called again; an evaluator of the rounds is not called again)."""
    rounds = []

    def interrupt(done):
        rounds.append(done)
        signal.raise_signal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        call(STICK_SLIP, progress=interrupt)
    assert rounds == [25]

    def stop(done):
        rounds.append(done)
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        call(STICK_SLIP, progress=stop)
    assert rounds == [25, 25]
    s = hs.Scenario.preset("map-stick-slip").with_run(cycles=3)
    evaluated = []

    def evaluate(points):
        evaluated.append(len(points))
        return hs._core.map_points(s._c, STICK_SLIP["x"], STICK_SLIP["y"], points)
    with pytest.raises(KeyboardInterrupt):
        hs._core.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=evaluate,
                     progress=lambda done, total: interrupt(done))
    assert evaluated == [25] and rounds == [25, 25, 25]


def test_an_evaluators_error_stops_the_map():
    """The evaluator a client map hands to the C++ refinement (a Python function of a round's
    points): its exception, or values it should not have returned, end the map with that error."""
    s = hs.Scenario.preset("map-stick-slip").with_run(cycles=3)
    c = hs._core
    rounds = []

    def failing(points):
        rounds.append(len(points))
        if len(rounds) == 2:
            raise OSError("lost the cluster")
        return c.map_points(s._c, STICK_SLIP["x"], STICK_SLIP["y"], points)
    with pytest.raises(OSError, match="lost the cluster"):
        c.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=failing)
    assert rounds == [25, 21]
    with pytest.raises(ValueError, match="map evaluator: 24 values for 25 points"):
        c.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=lambda p: [("ok", "", 0, 0, 0, 0, 0, 0, 0, 0,
                                                                                    "no_stick")] * (len(p) - 1))
    with pytest.raises(ValueError, match="unknown status 'fine'"):
        c.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=lambda p: [("fine", "", 0, 0, 0, 0, 0, 0, 0, 0,
                                                                                    "no_stick")] * len(p))
    with pytest.raises(TypeError, match="map evaluator"):
        c.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=lambda p: [("ok", "", "x", 0, 0, 0, 0, 0, 0, 0,
                                                                                    "no_stick")] * len(p))
    # The evaluator that map_points is, called directly: the local map.
    pd.testing.assert_frame_equal(hs._map_frame(c.map(s._c, STICK_SLIP["x"], STICK_SLIP["y"], 5, 1, evaluate=lambda p:
                                                     c.map_points(s._c, STICK_SLIP["x"], STICK_SLIP["y"], p))),
                                  call(STICK_SLIP))


@pytest.mark.parametrize("processes", [False, True])
def test_a_map_over_a_cluster_equals_the_local_map(processes):
    distributed = pytest.importorskip("distributed")
    import hydroservo.dask
    local = {case: call(CASES[case][1]) for case in ("stick-slip", "refused-points")}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=processes,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        pd.testing.assert_frame_equal(call(STICK_SLIP, client=client), local["stick-slip"])
        assert call(STICK_SLIP, client=client).attrs == local["stick-slip"].attrs
        # Chunks of 3 points (a round of 25 in 9 tasks), two C++ threads per task.
        pd.testing.assert_frame_equal(call(STICK_SLIP, client=client, chunk_size=3, threads=2), local["stick-slip"])
        kw = dict(CASES["refused-points"][1])
        pd.testing.assert_frame_equal(hydroservo.dask.map(client, kw.pop("scenario"), kw.pop("x"), kw.pop("y"), **kw),
                                      local["refused-points"])
        with pytest.raises(ValueError, match="chunk_size 0: expected a whole number >= 1"):
            call(STICK_SLIP, client=client, chunk_size=0)
        with pytest.raises(ValueError, match="--x stictio=0.18:0.6: unknown key"):
            call(STICK_SLIP, client=client, x="stictio=0.18:0.6")


OVERLAY = dict(x="stribeck_velocity=0.02:1:log", y="viscous=0:0.8", n=3, duration=20)
OVERLAY_SETS = {"input": "step", "friction_model": "stribeck", "coulomb": 0.1, "stiction": 0.2, "step": 1000,
                "feedback_gain": 0.0001}


def test_overlays_equal_the_clis_overlay_file(cli, tmp_path):
    sets = [a for k, v in OVERLAY_SETS.items() for a in ("--set", "%s=%s" % (k, v))]
    code, out, err = cli("map", "--x", OVERLAY["x"], "--y", OVERLAY["y"], "--n", 3, "--duration", 20, *sets,
                         "--csv", tmp_path / "m.csv", "--overlay", tmp_path / "line.csv")
    assert code == 0, err
    table = read_cli_csv(tmp_path / "line.csv")
    s = hs.Scenario.preset("default").with_params(**OVERLAY_SETS)
    kw = dict(OVERLAY)
    df = hs.map_overlays(s, kw.pop("x"), kw.pop("y"), **kw)
    assert list(df.columns) == ["line", "segment", "stribeck_velocity", "viscous"]
    assert len(df) > 3 and (df["line"] == "sliding").all()
    assert_same_table(df, table)
    assert df.attrs["lines"]["sliding"]["why"] == ""
    # A map without a line that applies is refused as --overlay is (whatever lines there are).
    code, out, err = cli("map", "--preset", "map-stick-slip", "--x", STICK_SLIP["x"], "--y", STICK_SLIP["y"], "--n", 5,
                         "--csv", tmp_path / "m2.csv", "--overlay", tmp_path / "line2.csv")
    if code == 2:
        with pytest.raises(ValueError) as e:
            hs.map_overlays("map-stick-slip", STICK_SLIP["x"], STICK_SLIP["y"], n=5)
        assert str(e.value) == err.decode().strip().removeprefix("hydroservo-cli: ")
    else:
        assert code == 0, err
        assert_same_table(hs.map_overlays("map-stick-slip", STICK_SLIP["x"], STICK_SLIP["y"], n=5),
                          read_cli_csv(tmp_path / "line2.csv"))
