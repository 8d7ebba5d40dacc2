"""scripts/python-env.sh, which picks the Python the scripts install into and run (issue 26; README, "The two
commands"): $PYTHON as given, an active virtual environment, the checkout's .venv, a new .venv when python3
is externally managed (PEP 668, Debian's /usr/bin/python3), else python3 as it is.

Each test sources the script in a fresh bash with a PATH and environment of its own, and a checkout in
tmp_path (GRASPOPT_CHECKOUT). Its "python3" is this test's own interpreter started with a stdlib folder of
its own (PYTHONHOME: the real stdlib's entries linked), which holds an EXTERNALLY-MANAGED file or not. New
venvs are made with --without-pip (GRASPOPT_VENV_OPTIONS), a fraction of a second; the set-up itself makes
them with pip."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "python-env.sh"
SYSTEM_PATH = ["/usr/bin", "/bin"]  # bash, dirname, id, rm


def fake_python3(root: Path, managed: bool) -> Path:
    """A bin folder whose python3 is this interpreter with its own stdlib folder; returns the bin folder."""
    stdlib = Path(sysconfig.get_path("stdlib"))  # in a venv, its base's
    home = root / ("managed" if managed else "plain")
    lib = home / sys.platlibdir / stdlib.name
    lib.mkdir(parents=True)
    for entry in stdlib.iterdir():
        if entry.name != "EXTERNALLY-MANAGED":
            (lib / entry.name).symlink_to(entry)
    if managed:
        (lib / "EXTERNALLY-MANAGED").write_text("[externally-managed]\nError=use a venv\n")
    real = os.path.realpath(getattr(sys, "_base_executable", None) or sys.executable)
    bin_dir = home / "bin"
    bin_dir.mkdir()
    (bin_dir / "python3").write_text(f"#!/bin/sh\nPYTHONHOME='{home}' exec '{real}' \"$@\"\n")
    (bin_dir / "python3").chmod(0o755)
    return bin_dir


def decide(checkout: Path, path: list[str], **env: str) -> tuple[str, list[str], str, str]:
    """Source the script: the PYTHON it exports, its PATH, the python3 that PATH finds, and its stderr."""
    full_env = {"PATH": os.pathsep.join(path), "GRASPOPT_CHECKOUT": str(checkout),
                "GRASPOPT_VENV_OPTIONS": "--without-pip", **env}
    r = subprocess.run(["bash", "-c", '. "$0"; printf "%s\\n%s\\n" "$PYTHON" "$PATH"; command -v python3',
                        str(SCRIPT)], env=full_env, cwd=checkout, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    python, path_after, python3 = r.stdout.splitlines()
    return python, path_after.split(os.pathsep), python3, r.stderr


def prefix_of(python: str) -> Path:
    out = subprocess.run([python, "-c", "import sys; print(sys.prefix)"], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    return Path(out.strip()).resolve()


@pytest.fixture
def checkout(tmp_path: Path) -> Path:
    (tmp_path / "checkout").mkdir()
    return tmp_path / "checkout"


def test_an_externally_managed_python3_gets_a_venv_in_the_checkout_then_keeps_it(tmp_path, checkout):
    managed = fake_python3(tmp_path, managed=True)
    python, path, python3, err = decide(checkout, [str(managed), *SYSTEM_PATH])
    venv = checkout / ".venv"
    assert python == str(venv / "bin" / "python")
    assert prefix_of(python) == venv.resolve()
    assert path[0] == str(venv / "bin") and python3 == str(venv / "bin" / "python3")
    assert err.count("\n") == 1 and "created now" in err and "PEP 668" in err and "bin/activate" in err
    made = (venv / "pyvenv.cfg").stat().st_mtime_ns
    # the next script (another run of setup.sh, paper.sh) takes the same .venv, and does not make it again
    python, path, python3, err = decide(checkout, [str(managed), *SYSTEM_PATH])
    assert python == str(venv / "bin" / "python") and path[0] == str(venv / "bin")
    assert "using the virtual environment" in err and "created now" not in err
    assert (venv / "pyvenv.cfg").stat().st_mtime_ns == made


def test_a_python3_not_externally_managed_is_used_as_it_is(tmp_path, checkout):
    plain = fake_python3(tmp_path, managed=False)
    given_path = [str(plain), *SYSTEM_PATH]
    python, path, python3, err = decide(checkout, given_path)
    assert python == "python3" and path == given_path and python3 == str(plain / "python3")
    assert err == "" and not (checkout / ".venv").exists()


def test_the_checkout_venv_comes_before_python3(tmp_path, checkout):
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(checkout / ".venv")], check=True, timeout=60)
    plain = fake_python3(tmp_path, managed=False)
    python, path, _, err = decide(checkout, [str(plain), *SYSTEM_PATH])
    assert python == str(checkout / ".venv" / "bin" / "python") and path[0] == str(checkout / ".venv" / "bin")
    assert "using the virtual environment" in err


def test_an_active_venv_is_used_as_it_is(tmp_path, checkout):
    venv = tmp_path / "active"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=60)
    managed = fake_python3(tmp_path, managed=True)
    # activated ($VIRTUAL_ENV), with the externally managed python3 first on PATH all the same
    python, path, python3, err = decide(checkout, [str(managed), *SYSTEM_PATH], VIRTUAL_ENV=str(venv))
    assert python == str(venv / "bin" / "python") and python3 == str(venv / "bin" / "python3")
    assert err == "" and not (checkout / ".venv").exists()
    # not activated, its python3 first on PATH
    python, path, python3, err = decide(checkout, [str(venv / "bin"), str(managed), *SYSTEM_PATH])
    assert Path(python).parent == venv / "bin" and prefix_of(python) == venv.resolve()
    assert err == "" and not (checkout / ".venv").exists()


def test_a_given_python_is_used_and_nothing_is_made(tmp_path, checkout):
    managed = fake_python3(tmp_path, managed=True)
    other = fake_python3(tmp_path / "other", managed=True)
    python, path, python3, err = decide(checkout, [str(managed), *SYSTEM_PATH], PYTHON=str(other / "python3"))
    assert python == str(other / "python3") and path[0] == str(other) and python3 == str(other / "python3")
    assert err == "" and not (checkout / ".venv").exists()


def test_a_script_run_by_another_keeps_its_decision(tmp_path, checkout):
    """setup.sh run by paper.sh or test.sh: PYTHON and GRASPOPT_PYTHON_ENV exported, nothing decided again."""
    managed = fake_python3(tmp_path, managed=True)
    given_path = [str(managed), *SYSTEM_PATH]
    python, path, _, err = decide(checkout, given_path, PYTHON="/decided/python", GRASPOPT_PYTHON_ENV="1")
    assert python == "/decided/python" and path == given_path and err == ""
    assert not (checkout / ".venv").exists()
    # without the mark, a PYTHON that is no command is refused, naming it
    r = subprocess.run(["bash", "-c", '. "$0"', str(SCRIPT)], capture_output=True, text=True, timeout=60,
                       env={"PATH": os.pathsep.join(given_path), "PYTHON": "/decided/python",
                            "GRASPOPT_CHECKOUT": str(checkout)})
    assert r.returncode == 1 and "PYTHON=/decided/python is not a command" in r.stderr
