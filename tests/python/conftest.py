"""Shared fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt)."""
import os
import pathlib
import shutil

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


@pytest.fixture(scope="session", autouse=True)
def _temp_folders_removed_when_passed(request, tmp_path_factory):
    """The session's tmp_path folders go once every test passed; a failure keeps them and says
    where (pytest itself keeps the last three sessions' folders)."""
    yield
    base = tmp_path_factory.getbasetemp()
    if request.session.testsfailed == 0:
        shutil.rmtree(base, ignore_errors=True)
        current = base.parent / "pytest-current"  # pytest's link to the newest session folder
        if current.is_symlink() and pathlib.Path(os.readlink(current)) == base:
            current.unlink(missing_ok=True)
    else:
        reporter = request.config.pluginmanager.get_plugin("terminalreporter")
        reporter.write_line(f"the failed tests' files are kept in {base}")
