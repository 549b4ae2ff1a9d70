"""Shared fixtures of the Python tests (run by CTest with PYTHONPATH=<build>/python)."""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MAVMPC_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
SCENARIOS = SOURCE_DIR / "config" / "scenarios"
VEHICLES = SOURCE_DIR / "config" / "vehicles"


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    """The mavmpc program of the same build (CTest passes it as MAVMPC_CLI)."""
    path = os.environ.get("MAVMPC_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("MAVMPC_CLI not set (run through CTest)")
    return path
