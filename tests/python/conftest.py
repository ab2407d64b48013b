"""Shared fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def root():
    """The repository root."""
    return ROOT


@pytest.fixture
def experiment():
    """The path of a shipped scenario by name."""
    return lambda name: str(ROOT / "experiments" / f"{name}.yaml")


@pytest.fixture
def vfgrasp_bin():
    """The vfgrasp executable of the same build."""
    return os.environ["VFGRASP_BIN"]
