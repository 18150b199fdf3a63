"""A batch or a regime map across machines, over a dask.distributed client.

    from dask.distributed import Client
    import hydroservo as hs, hydroservo.dask
    client = Client("tcp://HOST:8786")          # `dask scheduler` there, `dask worker tcp://HOST:8786` elsewhere
    df = hydroservo.dask.batch(client, [{"coulomb": c / 100, "stiction": c / 50} for c in range(1, 1001)])

The batch is cut into chunks of `chunk` runs: a task carries only its chunk of the plan (the base
scenario's JSON and its override rows, or its scenarios' JSON) and returns only the chunk's summary
rows, so the scheduler's per-task overhead (a few hundred microseconds to milliseconds) is paid
per chunk, not per run. A worker lost mid-batch has its chunks run again elsewhere (the scheduler
reschedules a lost worker's tasks; `retries` covers a task that raised); the rows are put together
by chunk index, so nothing is lost or counted twice. The DataFrame equals `hydroservo.batch`'s.

A regime map (`hydroservo.map(..., client=client)`, or `map(client, ...)` here) refines on the
calling machine and sends each round's new points to the cluster in chunks; a task carries the
scenario's JSON, the two axes and its chunk's (x, y) values, and returns the points' statuses,
metrics and classes. The rounds depend on each other (a round's points are where the previous
rounds' classes disagree), so a map has as many waits for the cluster as it has rounds.
"""

import hydroservo as _hs


def _chunk_rows(chunk, threads, max_steps):
    """One task: the summary rows of one chunk (runs on a worker, which imports hydroservo)."""
    import hydroservo as hs
    return hs._run_rows(chunk, 0, hs._size(chunk), threads, max_steps)


def _chunks(plan, chunk):
    n = _hs._size(plan)
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        if plan["kind"] == "scenarios":
            yield {"kind": "scenarios", "scenarios": plan["scenarios"][start:stop]}
        else:
            yield {"kind": "overrides", "base": plan["base"], "keys": plan["keys"], "rows": plan["rows"][start:stop],
                   "first_row": start + 1}


def batch(client, scenarios_or_overrides, base=None, *, chunk=256, threads_per_task=1, retries=3, duration=None,
          cycles=None, output_step=None, max_steps=None, progress=None):
    """`hydroservo.batch` over a dask.distributed `client` (see the module's text).

    threads_per_task: the C++ worker threads of one task (1: Dask's own worker threads give the
    parallelism; each task releases the GIL, so a threaded worker runs several at once).
    progress(done, total) is called as chunks come back.
    """
    from dask.distributed import as_completed

    if int(chunk) < 1:
        raise ValueError("chunk %r: expected a whole number >= 1" % (chunk,))
    plan = _hs._plan(scenarios_or_overrides, base, duration, cycles, output_step)
    chunks = list(_chunks(plan, int(chunk)))
    steps = _hs._steps(max_steps)
    threads = _hs._threads(threads_per_task)
    # The base scenario and rows of every chunk are checked here, before anything is sent: a bad
    # header or value type fails at once with the local message.
    if chunks and plan["kind"] == "overrides":
        _hs._core.batch_overrides(_hs._core.scenario_from_json(plan["base"], "base"), plan["keys"], [], 1, 0)
    futures = client.map(_chunk_rows, chunks, threads=threads, max_steps=steps, retries=int(retries), pure=False,
                         key=["hydroservo-chunk-%d-%s" % (i, _token()) for i in range(len(chunks))])
    index = {f.key: i for i, f in enumerate(futures)}
    parts = [None] * len(chunks)
    done = 0
    try:
        for future in as_completed(futures):
            parts[index[future.key]] = future.result()
            done += len(parts[index[future.key]])
            if progress is not None:
                progress(done, _hs._size(plan))
    finally:
        client.cancel([f for f in futures if not f.done()])
    rows = [row for part in parts for row in part]
    return _hs._frame(plan, rows)


def _token():
    import uuid
    return uuid.uuid4().hex[:12]


# --- regime maps ---

def _map_chunk(plan, points, threads):
    """One task: the values of a chunk of a map's points (map_points' tuples), run on a worker."""
    import hydroservo as hs
    base = hs._core.scenario_from_json(plan["scenario"], "scenario")
    return hs._core.map_points(base, plan["x"], plan["y"], points, threads)


def _map_evaluator(client, scenario_json, x, y, threads, chunk_size, retries):
    """The evaluator of hydroservo.map over `client`: called with a round's points [(x, y)], it
    submits them in chunks and returns their values in the points' order."""
    if chunk_size is not None and (isinstance(chunk_size, bool) or int(chunk_size) != chunk_size or chunk_size < 1):
        raise ValueError("chunk_size %r: expected a whole number >= 1 (or None: about two chunks per worker thread)"
                         % (chunk_size,))
    if isinstance(retries, bool) or int(retries) != retries or retries < 0:
        raise ValueError("retries %r: expected a whole number >= 0" % (retries,))
    plan = {"scenario": scenario_json, "x": x, "y": y}
    token = _token()
    rounds = [0]

    def evaluate(points):
        size = chunk_size
        if size is None:
            workers = max(1, sum(client.nthreads().values()))
            size = min(256, max(1, -(-len(points) // (2 * workers))))
        size = int(size)
        chunks = [points[k:k + size] for k in range(0, len(points), size)]
        rounds[0] += 1
        futures = client.map(_map_chunk, [plan] * len(chunks), chunks, threads=threads, retries=int(retries),
                             pure=False, key=["hydroservo-map-%s-%d-%d" % (token, rounds[0], k)
                                              for k in range(len(chunks))])
        try:
            parts = client.gather(futures)
        finally:
            client.cancel([f for f in futures if not f.done()])
        return [value for part in parts for value in part]
    return evaluate


def map(client, scenario, x, y, **options):
    """`hydroservo.map(scenario, x, y, client=client, **options)`."""
    return _hs.map(scenario, x, y, client=client, **options)
