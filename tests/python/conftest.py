"""Shared fixtures of the graspq Python tests: paths handed over by CTest (tests/python/CMakeLists.txt)
and a helper that runs the CLI."""

import json
import os
import subprocess
from pathlib import Path

import pytest


def _env_path(name):
    value = os.environ.get(name)
    if not value:
        pytest.skip(f"{name} not set (run the tests through ctest)")
    return Path(value)


@pytest.fixture(scope="session")
def data_dir():
    return _env_path("GRASPQ_DATA_DIR")


@pytest.fixture(scope="session")
def cli():
    path = _env_path("GRASPQ_CLI")

    def run(*args, check=True):
        proc = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"graspq {' '.join(map(str, args))} exited {proc.returncode}: {proc.stderr}")
        return proc

    return run


@pytest.fixture(scope="session")
def score_cli(cli):
    """The JSON document of `graspq score FILE`."""
    cache = {}

    def score(path):
        if path not in cache:
            cache[path] = json.loads(cli("score", path).stdout)
        return cache[path]

    return score
