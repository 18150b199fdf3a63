"""Shared fixtures of the hydroservo pytest suite (run by ctest as tst_python, or by hand:
PYTHONPATH=build/python HS_CLI=build/bin/hydroservo-cli /usr/bin/python3 -m pytest python/tests)."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pandas as pd
import pytest


@pytest.fixture(scope="session")
def cli():
    """Run hydroservo-cli (HS_CLI, else build/bin beside the package) and return (code, stdout, stderr)."""
    path = os.environ.get("HS_CLI")
    if not path:
        import hydroservo
        path = str(pathlib.Path(hydroservo.__file__).resolve().parents[2] / "bin" / "hydroservo-cli")
    if not os.path.exists(path):
        pytest.fail("hydroservo-cli not found at %s (set HS_CLI)" % path)

    def run(*args, input=None):
        p = subprocess.run([path, *map(str, args)], capture_output=True, input=input, timeout=600)
        return p.returncode, p.stdout, p.stderr
    return run


def read_cli_csv(path):
    """A CLI CSV read with every digit (pandas' round-trip parser)."""
    return pd.read_csv(path, float_precision="round_trip")


def same_bits(a, b):
    a = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    b = np.ascontiguousarray(np.asarray(b, dtype=np.float64))
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def without_wall_time(summary):
    s = json.loads(json.dumps(summary))
    s.pop("wall_time_s", None)
    s.pop("source", None)
    return s
