"""The pip install carries the C++ library for C++ users (issue 26): its library, headers and CMake package live
under the Python package (graspopt/lib, graspopt/include; they were in site-packages' root), and
`python -m graspopt --cmakedir` names the CMake folder, as pybind11's `--cmakedir` does, so a C++ project
finds the installed core with find_package(graspopt) instead of building it a second time."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import graspopt

REPO = Path(__file__).resolve().parents[1]
CONSUMER = REPO / "cpp/tests/consumer"


def cmakedir() -> Path:
    out = subprocess.run([sys.executable, "-m", "graspopt", "--cmakedir"], capture_output=True, text=True, check=True)
    return Path(out.stdout.strip())


def test_cmakedir_is_inside_the_package():
    d = cmakedir()
    package = Path(graspopt.__file__).resolve().parent
    assert d == package / "lib/cmake/graspopt"
    assert (d / "graspoptConfig.cmake").is_file() and (d / "graspoptTargets.cmake").is_file()
    assert (package / "include/graspopt/search.hpp").is_file()
    assert any((package / "lib").glob("libgraspopt.*"))
    # the imported target's headers are the package's own, not a folder of site-packages' root
    assert "${_IMPORT_PREFIX}/graspopt/include" in (d / "graspoptTargets.cmake").read_text()


def _configure(tmp_path) -> Path:
    if shutil.which("cmake") is None:
        pytest.skip("no cmake")
    build = tmp_path / "build"
    r = subprocess.run(["cmake", "-S", str(CONSUMER), "-B", str(build), f"-Dgraspopt_DIR={cmakedir()}"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return build


def test_a_cpp_project_finds_the_installed_core(tmp_path):
    """find_package(graspopt) against the pip install configures (its imported target's include folder and
    library exist: CMake checks them)."""
    _configure(tmp_path)


@pytest.mark.long
def test_a_cpp_project_builds_and_runs_against_the_installed_core(tmp_path):
    build = _configure(tmp_path)
    r = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    run = subprocess.run([str(build / "consumer"), str(REPO / "examples/paper-case1.toml")], capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
