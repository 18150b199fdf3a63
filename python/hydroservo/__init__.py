"""HydroServo from Python: the exact hybrid servo model, one run or thousands.

    import hydroservo as hs
    s = hs.Scenario.preset("default").with_params(coulomb=0.2, stiction=0.3)
    r = hs.run(s, cycles=5)
    r.samples["v"], r.events, r.summary["analysis"]["stuck_fraction"], r.to_pandas()
    df = hs.batch([{"coulomb": c, "stiction": 2 * c} for c in (0.05, 0.1, 0.2)], base=s)

Every run is the C++ engine's (the same samples, bit for bit, as `hydroservo-cli`'s CSV); a
batch runs on the engine's worker threads with the GIL released. `hydroservo.dask.batch` spreads
a batch over a dask.distributed cluster. Errors are ValueError with the CLI's messages (the key,
the value and the range) and MemoryError beyond the memory cap (HYDROSERVO_MAX_MEMORY).
"""

import io
import json
import os
import pathlib

import numpy as np

from . import _core

__version__ = _core.__version__
__all__ = ["Scenario", "Result", "FitResult", "run", "batch", "map", "map_overlays", "map_metrics",
           "frequency_response", "fit", "presets", "parameters", "physical_keys", "preset_directory"]


def preset_directory():
    """Where the presets are: $HYDROSERVO_PRESET_DIR, else beside the package (build tree or install)."""
    env = os.environ.get("HYDROSERVO_PRESET_DIR")
    if env:
        return env
    here = pathlib.Path(__file__).resolve().parent
    # <build>/python/hydroservo -> <build>/share; <prefix>/lib/python3.X/dist-packages/hydroservo -> <prefix>/share
    for up in (2, 4, 5):
        candidate = here.parents[up - 1] / "share" / "hydroservo" / "presets"
        if candidate.is_dir():
            return str(candidate)
    return str(pathlib.Path("/usr/local/share/hydroservo/presets"))


class Scenario:
    """A scenario: the parameters (nondimensional), the run length and output step, a physical base.

    Immutable: every `with_*` returns a new scenario. Pickles through its JSON form.
    """

    __slots__ = ("_c",)

    def __init__(self, _c=None):
        if _c is None:
            _c = _core.scenario_preset(preset_directory(), "default")
        object.__setattr__(self, "_c", _c)

    # --- construction ---
    @classmethod
    def preset(cls, name="default"):
        """A preset by name (see `presets()`)."""
        return cls(_core.scenario_preset(preset_directory(), str(name)))

    @classmethod
    def from_file(cls, path):
        """A scenario file (JSON), read as strictly as the CLI reads it."""
        return cls(_core.scenario_from_file(os.fspath(path)))

    @classmethod
    def from_json(cls, text, source="scenario"):
        return cls(_core.scenario_from_json(text, source))

    @classmethod
    def from_dict(cls, d):
        """The dict of a scenario file (`to_dict()` gives one)."""
        return cls.from_json(json.dumps(d), "dict")

    def to_json(self):
        return self._c.to_json()

    def to_dict(self):
        return json.loads(self._c.to_json())

    def save(self, path):
        pathlib.Path(path).write_text(self.to_json())

    # --- edits ---
    def with_params(self, **values):
        """Parameters by key (see `parameters()`): numbers, or a choice by name (input="step")."""
        return Scenario(self._c.with_params(values))

    def with_physical(self, **values):
        """Physical values in SI (see `physical_keys()`), as --set-physical: mass=12.5, supply_pressure=7e6."""
        return Scenario(self._c.with_physical(values))

    def with_run(self, duration=None, cycles=None, output_step=None):
        """The run's length (nondimensional time, or input cycles) and output step."""
        return Scenario(self._c.with_run(duration, cycles, output_step))

    # --- reading ---
    @property
    def name(self):
        return self._c.name

    @property
    def description(self):
        return self._c.description

    @property
    def params(self):
        """Every parameter's value (a choice as its name)."""
        return self._c.params()

    @property
    def physical(self):
        """Every physical key's value in SI, through the scenario's physical base."""
        return self._c.physical()

    @property
    def duration(self):
        """The run's length in nondimensional time (cycles converted at the input frequency)."""
        return self._c.effective_duration

    @property
    def output_step(self):
        return self._c.effective_output_step

    @property
    def family(self):
        """(parameter, values) of the scenario's family, or ("", [])."""
        return self._c.family

    def __eq__(self, other):
        return isinstance(other, Scenario) and self._c == other._c

    def __hash__(self):
        return hash(self.to_json())

    def __setattr__(self, name, value):
        raise AttributeError("a Scenario is immutable: use with_params, with_physical or with_run")

    def __reduce__(self):
        return (Scenario.from_json, (self.to_json(),))

    def __repr__(self):
        return "Scenario(%r, duration=%g, output_step=%g)" % (self.name, self.duration, self.output_step)


def _samples_dtype():
    fields = []
    for key, is_flag, _name, _unit in _core.signal_columns():
        fields.append((key, np.int8 if (is_flag or key == "mode") else np.float64))
    return np.dtype(fields)


_SAMPLES_DTYPE = _samples_dtype()
_EVENTS_DTYPE = np.dtype([("kind", "U24"), ("index", np.int64), ("t", np.float64), ("from", "U24"), ("to", "U24"),
                          ("p1", np.float64), ("p2", np.float64), ("y", np.float64), ("v", np.float64),
                          ("bristle", np.float64), ("cav1", np.bool_), ("cav2", np.bool_)])


def _structured(table):
    out = np.empty(table.shape[0], dtype=_SAMPLES_DTYPE)
    for c, name in enumerate(_SAMPLES_DTYPE.names):
        out[name] = table[:, c]
    return out


class Result:
    """One run: `samples` (numpy structured array, the CLI CSV's columns), `events`, `summary`."""

    def __init__(self, scenario, samples, events, summary, status, message):
        self.scenario = scenario
        self.samples = samples
        self.events = events
        self.summary = summary
        self.status = status      # "ok", or "failed" for a run that ended early (its samples up to there)
        self.message = message    # why a failed run ended, with the last good state

    @property
    def ok(self):
        return self.status == "ok"

    def to_pandas(self):
        """The samples as a DataFrame (the CLI CSV's columns)."""
        import pandas as pd
        return pd.DataFrame(self.samples)

    def events_frame(self):
        import pandas as pd
        return pd.DataFrame(self.events)

    def __reduce__(self):
        return (Result, (self.scenario, self.samples, self.events, self.summary, self.status, self.message))

    def __repr__(self):
        return "Result(%r, %d samples, %d events, status=%r)" % (self.scenario.name, len(self.samples),
                                                                 len(self.events), self.status)


def _scenario(s):
    if isinstance(s, Scenario):
        return s
    if isinstance(s, str):
        return Scenario.preset(s)
    if isinstance(s, dict):
        return Scenario.from_dict(s)
    raise TypeError("expected a Scenario, a preset name or a scenario dict, got %s" % type(s).__name__)


def _steps(max_steps):
    if max_steps is None:
        return 0
    if int(max_steps) < 1:
        raise ValueError("max_steps %r: expected a whole number >= 1 (or None: no cap)" % (max_steps,))
    return int(max_steps)


def _threads(threads):
    if threads is None:
        return 0
    if int(threads) < 1:
        raise ValueError("threads %r: expected a whole number >= 1 (or None: one per core)" % (threads,))
    return int(threads)


def run(scenario, duration=None, cycles=None, output_step=None, *, events=True, max_steps=None, max_memory=None):
    """Run a scenario (a Scenario, a preset name or a scenario dict) and return its Result.

    duration / cycles / output_step override the scenario's. max_steps caps the step attempts of
    the run: past it the run ends early, with status "failed", the reason in `message` and its
    samples up to there (as the CLI's work caps do). The GIL is released while the run goes on.
    """
    s = _scenario(scenario)
    if duration is not None or cycles is not None or output_step is not None:
        s = s.with_run(duration, cycles, output_step)
    d = _core.run(s._c, _steps(max_steps), bool(events), max_memory)
    ev = np.array([tuple(e) for e in d["events"]], dtype=_EVENTS_DTYPE)
    return Result(s, _structured(d["samples"]), ev, json.loads(d["summary"]), d["status"], d["message"])


# --- batches ---

def _overrides(table):
    """(keys, rows) of a table of overrides: a DataFrame, a dict of columns, or a list of dicts."""
    try:
        import pandas as pd
        if isinstance(table, pd.DataFrame):
            keys = [str(k) for k in table.columns]
            return keys, [list(r) for r in table.itertuples(index=False, name=None)], table.reset_index(drop=True)
    except ImportError:  # pragma: no cover - pandas is a dependency
        pass
    if isinstance(table, dict):
        keys = [str(k) for k in table]
        columns = [list(v) for v in table.values()]
        if len({len(c) for c in columns}) > 1:
            raise ValueError("overrides: the columns have different lengths")
        rows = [list(r) for r in zip(*columns)] if columns else []
        return keys, rows, None
    rows = list(table)
    if not all(isinstance(r, dict) for r in rows):
        raise TypeError("overrides: expected a DataFrame, a dict of columns or a list of dicts")
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(str(k))
    for n, r in enumerate(rows, 1):
        missing = [k for k in keys if k not in r]
        if missing:
            raise ValueError("overrides row %d: no value for %s (every row names the same keys)" % (n, ", ".join(missing)))
    return keys, [[r[k] for k in keys] for r in rows], None


def _plan(scenarios_or_overrides, base, duration, cycles, output_step):
    """What a batch runs: ("scenarios", [json...]) or ("overrides", base json, keys, rows, frame)."""
    items = scenarios_or_overrides
    if isinstance(items, (list, tuple)) and items and all(isinstance(x, Scenario) for x in items):
        scenarios = list(items)
        if duration is not None or cycles is not None or output_step is not None:
            scenarios = [s.with_run(duration, cycles, output_step) for s in scenarios]
        return {"kind": "scenarios", "scenarios": [s.to_json() for s in scenarios],
                "names": [s.name for s in scenarios]}
    b = _scenario(base if base is not None else "default")
    if duration is not None or cycles is not None or output_step is not None:
        b = b.with_run(duration, cycles, output_step)
    keys, rows, frame = _overrides(items)
    return {"kind": "overrides", "base": b.to_json(), "keys": keys, "rows": rows, "frame": frame}


def _run_rows(plan, start, stop, threads, max_steps, progress=None, max_memory=None):
    """The raw summary rows of plan's runs [start, stop)."""
    if plan["kind"] == "scenarios":
        cs = [_core.scenario_from_json(t, "scenario") for t in plan["scenarios"][start:stop]]
        return _core.batch_scenarios(cs, threads, max_steps, progress, max_memory)
    base = _core.scenario_from_json(plan["base"], "base")
    first = plan.get("first_row", 1) + start
    return _core.batch_overrides(base, plan["keys"], plan["rows"][start:stop], threads, max_steps, progress, max_memory,
                                 first)


def _size(plan):
    return len(plan["scenarios"]) if plan["kind"] == "scenarios" else len(plan["rows"])


def _frame(plan, rows):
    """The DataFrame of a batch: the override columns (or the scenario names), then the summary's."""
    import pandas as pd
    columns = _core.run_columns()
    data = {}
    for c, (name, kind) in enumerate(columns):
        values = [r[c] for r in rows]
        if kind == "number":
            data[name] = pd.array([np.nan if v is None else v for v in values], dtype="float64")
        elif kind == "count":
            data[name] = pd.array(values, dtype="Int64")
        elif kind == "flag":
            data[name] = pd.array(values, dtype="boolean")
        else:
            data[name] = pd.array(["" if v is None else v for v in values], dtype=object)
    summary = pd.DataFrame(data)
    if plan["kind"] == "scenarios":
        left = pd.DataFrame({"scenario": pd.array(plan["names"], dtype=object)})
    elif plan.get("frame") is not None:
        left = plan["frame"]
    else:
        left = pd.DataFrame({k: [r[i] for r in plan["rows"]] for i, k in enumerate(plan["keys"])})
        if not plan["keys"]:
            left = pd.DataFrame(index=range(len(rows)))
    left = left.reset_index(drop=True)
    clash = [c for c in left.columns if c in summary.columns]
    if clash:
        raise ValueError("overrides: the key(s) %s are also summary columns" % ", ".join(clash))
    return pd.concat([left, summary], axis=1)


def batch(scenarios_or_overrides, base=None, *, threads=None, duration=None, cycles=None, output_step=None,
          max_steps=None, progress=None, max_memory=None):
    """Many runs on the C++ worker pool (GIL released), one summary row each, in the input order.

    scenarios_or_overrides: a list of Scenario, or a table of overrides applied to `base` (a
    Scenario, preset name or dict; default: the default preset): a DataFrame whose columns are
    keys, a dict of columns, or a list of dicts. A key is a parameter ("coulomb", "input" by name),
    "physical.KEY" in SI ("physical.mass"), or "duration", "cycles", "output_step".
    A refused row (a bad value) or a failed run (max_steps, a failed step) has its status and
    message in its row; it never stops the batch. progress(done, total) is called as runs end;
    Ctrl+C cancels the batch and raises KeyboardInterrupt.
    """
    plan = _plan(scenarios_or_overrides, base, duration, cycles, output_step)
    rows = _run_rows(plan, 0, _size(plan), _threads(threads), _steps(max_steps), progress, max_memory)
    return _frame(plan, rows)


# --- regime maps ---

def _axis_text(name, axis):
    """A map axis as --x / --y take it: "KEY=LO:HI[:log]", or (key, lo, hi) or (key, lo, hi, "log")."""
    if isinstance(axis, str):
        return axis
    if isinstance(axis, (tuple, list)) and len(axis) in (3, 4):
        key, lo, hi = axis[:3]

        def end(v):
            # A whole number as written; a float as repr(), its shortest round-trip text, so that
            # the axis ends are these doubles exactly.
            if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
                return str(int(v))
            try:
                return repr(float(v))
            except (TypeError, ValueError):
                raise ValueError("%s %r: LO and HI must be numbers" % (name, tuple(axis))) from None
        return "%s=%s:%s%s" % (key, end(lo), end(hi), ":%s" % axis[3] if len(axis) == 4 else "")
    raise TypeError("%s: expected 'KEY=LO:HI[:log]' or (key, lo, hi[, 'log']), got %r" % (name, axis))


def _whole(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) and not (
            isinstance(value, (float, np.floating)) and float(value).is_integer()):
        raise ValueError("%s %r: expected a whole number" % (name, value))
    return int(value)


def map_metrics():
    """The metrics of a map point, in the map's column order: [(name, meaning)] (docs/model.md 12.2)."""
    return _core.map_metrics()


def _map_frame(d):
    import pandas as pd
    metrics = [name for name, _ in _core.map_metrics()]
    names = [d["x_key"], d["y_key"], "i", "j", "level", "status"] + metrics + ["class", "message"]
    columns = list(zip(*d["rows"])) if d["rows"] else [[] for _ in names]
    data = {}
    for c, name in enumerate(names):
        values = columns[c]
        if c < 2:
            data[name] = np.array(values, dtype=np.float64)
        elif name in ("i", "j", "level"):
            data[name] = np.array(values, dtype=np.int64)
        elif name in ("status", "class", "message"):
            data[name] = pd.array(values, dtype=object)
        else:
            data[name] = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    df = pd.DataFrame(data, columns=names)
    df.attrs["runs_per_level"] = list(d["runs_per_level"])
    df.attrs["finest"] = d["finest"]
    return df


def map(scenario, x, y, *, n=17, refine=0, metric=None, tolerance=None, threads=None, duration=None, cycles=None,
        output_step=None, client=None, chunk_size=None, retries=3, progress=None):
    """The regime map of `hydroservo-cli map` (docs/model.md section 12) as a DataFrame.

    x, y: "KEY=LO:HI" or "KEY=LO:HI:log" as --x / --y (a parameter, "physical.KEY" in SI, or
    duration, cycles, output_step), or (key, lo, hi) / (key, lo, hi, "log"). The scenario is run on
    n x n points and each cell whose known boundary points differ in class (or in `metric` by more
    than `tolerance`, 0.1) is split in four, down to `refine` levels; a round's new points are one
    batch on `threads` C++ worker threads (None: one per core), with the GIL released.

    client: a dask.distributed Client: each round's points go to the cluster in chunks of
    `chunk_size` points (None: about two chunks per worker thread, at most 256), each task running
    its chunk on `threads` C++ threads (None: 1); the same map as without a client.

    Returns one row per point run, in the order run, with the CLI CSV's columns: the two axis
    keys, i, j (on the finest grid), level, status, the metrics of map_metrics() (float64; NaN
    where a point did not run), class, message. df.attrs: runs_per_level, finest (points per axis).
    progress(done) is called after each round with the points run so far. Bad options raise
    ValueError with the CLI's message; Ctrl+C stops the map and raises KeyboardInterrupt.
    """
    s = _scenario(scenario)
    if duration is not None or cycles is not None or output_step is not None:
        s = s.with_run(duration, cycles, output_step)
    xt, yt = _axis_text("--x", x), _axis_text("--y", y)
    evaluate = None
    if client is not None:
        from . import dask as _dask
        evaluate = _dask._map_evaluator(client, s.to_json(), xt, yt, _threads(threads) or 1, chunk_size, retries)
    elif chunk_size is not None:
        raise ValueError("chunk_size applies to a map with client=")
    callback = None if progress is None else (lambda done, _total: progress(done))
    d = _core.map(s._c, xt, yt, _whole("--n", n), _whole("--refine", refine), "" if metric is None else str(metric),
                  None if tolerance is None else float(tolerance), _threads(threads) if client is None else 0,
                  evaluate, callback)
    return _map_frame(d)


def map_overlays(scenario, x, y, *, n=17, refine=0, samples=None, duration=None, cycles=None, output_step=None):
    """The analytic lines over a map's axes (`hydroservo-cli map --overlay`, docs/model.md 12.4) as
    a DataFrame of the overlay CSV's columns: line, segment (a polyline's number in its line), then
    the points under the two axis keys. df.attrs["lines"]: {name: {"label", "why"}} for every line
    (why: not empty when the line does not apply). samples: x values along the x axis (None: four
    per finest cell). ValueError (the CLI's message) when no line applies."""
    import pandas as pd
    s = _scenario(scenario)
    if duration is not None or cycles is not None or output_step is not None:
        s = s.with_run(duration, cycles, output_step)
    xt, yt = _axis_text("--x", x), _axis_text("--y", y)
    lines = _core.map_overlays(s._c, xt, yt, _whole("--n", n), _whole("--refine", refine),
                               0 if samples is None else _whole("samples", samples))
    xkey, ykey = xt.split("=", 1)[0].strip(), yt.split("=", 1)[0].strip()
    rows = [(name, k, p[0], p[1]) for name, _label, segments, _why in lines
            for k, segment in enumerate(segments) for p in segment]
    df = pd.DataFrame({"line": pd.array([r[0] for r in rows], dtype=object),
                       "segment": np.array([r[1] for r in rows], dtype=np.int64),
                       xkey: np.array([r[2] for r in rows], dtype=np.float64),
                       ykey: np.array([r[3] for r in rows], dtype=np.float64)})
    df.attrs["lines"] = {name: {"label": label, "why": why} for name, label, _segments, why in lines}
    return df


_FREQUENCY_DEFAULTS = _core.frequency_response_defaults  # the model's, as the CLI's and the GUI's


def frequency_response(scenario, omega_from, omega_to, points=_FREQUENCY_DEFAULTS["points"], *, linear_spacing=False,
                       tolerance=_FREQUENCY_DEFAULTS["tolerance"], min_cycles=_FREQUENCY_DEFAULTS["min_cycles"],
                       max_cycles=_FREQUENCY_DEFAULTS["max_cycles"], threads=None):
    """The describing function of the fundamental, as `hydroservo-cli freqresp`: a DataFrame with
    the columns of freqresp.csv (the same numbers, every digit)."""
    import pandas as pd
    s = _scenario(scenario)
    text = _core.frequency_response(s._c, float(omega_from), float(omega_to), int(points), not linear_spacing,
                                    float(tolerance), int(min_cycles), int(max_cycles), _threads(threads))
    return pd.read_csv(io.StringIO(text), float_precision="round_trip")


class FitResult:
    """A fit: `summary` (the dict of `hydroservo-cli fit --summary`), `fitted` (the Scenario with
    the fitted values) and `samples` (its run over the measurement's span)."""

    def __init__(self, summary, fitted, samples):
        self.summary = summary
        self.fitted = fitted
        self.samples = samples

    @property
    def parameters(self):
        return {k: v["value"] for k, v in self.summary["fit"]["parameters"].items()}

    @property
    def converged(self):
        return self.summary["fit"]["converged"]

    def __repr__(self):
        return "FitResult(%r, cost=%r, converged=%r)" % (self.parameters, self.summary["fit"]["cost"], self.converged)


def fit(scenario, measured, keys, *, bounds=None, weights=None, global_search="crs2", local_search="bobyqa",
        max_evaluations=1500, max_time=300.0):
    """Identify `keys` from a measured CSV, as `hydroservo-cli fit` (bounds: {key: (lo, hi)})."""
    s = _scenario(scenario)
    if isinstance(keys, str):
        keys = [k.strip() for k in keys.split(",")]
    bounds_text = ["%s=%r:%r" % (k, float(lo), float(hi)) for k, (lo, hi) in (bounds or {}).items()]
    d = _core.fit(s._c, os.fspath(measured), list(keys), bounds_text, {k: float(w) for k, w in (weights or {}).items()},
                  str(global_search), str(local_search), int(max_evaluations), float(max_time))
    return FitResult(json.loads(d["summary"]), Scenario(d["fitted"]), _structured(d["samples"]))


def presets():
    """The presets: [(name, title, description)]."""
    return _core.list_presets(preset_directory())


def parameters():
    """The parameter table: a dict per parameter (key, symbol, unit, group, description, range, default)."""
    return _core.parameters()


def physical_keys():
    """The physical keys (SI): [(key, symbol, unit, description)]."""
    return _core.physical_keys()
