"""Shared fixtures: the imuctl binary and the source tree the test run was configured with (ctest
sets IMUD_IMUCTL and IMUD_SOURCE_DIR; see python/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import pytest


def _required_env(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set: run these tests through ctest (python_pytest)")
    return value


@pytest.fixture(scope="session")
def imuctl():
    path = _required_env("IMUD_IMUCTL")
    assert os.access(path, os.X_OK), f"{path} is not an executable"

    def run(*args):
        return subprocess.run([path, *map(str, args)], check=True, capture_output=True, text=True).stdout

    return run


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(_required_env("IMUD_SOURCE_DIR"))


def tum_rows(path):
    """The data lines of a TUM file, as text: what a tool printed, digit for digit."""
    return [line for line in pathlib.Path(path).read_text().splitlines() if line and not line.startswith("#")]
