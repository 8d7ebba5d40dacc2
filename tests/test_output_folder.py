"""--out is written all or nothing: the files go to a staging folder inside it
and are moved into place at the end, so a run that fails or is interrupted
leaves the previous run's files byte for byte, a new result.json never sits
beside an old figure, and a lock beside the folder makes a second solve into
it refuse (exit 2). (What graspopt may replace there: test_output_safety.py.)"""

from __future__ import annotations

import fcntl
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from graspopt import cli, figures
from test_cli import small_toml


def snapshot(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def leftovers(out: Path) -> list:
    """Staging folders inside --out, and anything graspopt left beside it (the lock file stays, by design)."""
    inside = [p.name for p in out.iterdir() if p.name.startswith(".graspopt-")] if out.is_dir() else []
    beside = [p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.") and not p.name.endswith(".lock")]
    return sorted(inside + beside)


@pytest.fixture
def previous(tmp_path):
    """A finished solve with figures: (scenario file, --out, its files)."""
    path = small_toml(tmp_path)
    out = tmp_path / "out"
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet"]) == 0
    files = snapshot(out)
    assert {"result.json", "grasp.png", "worst_case.png", "base_map.png"} <= set(files)
    return path, out, files


def test_ctrl_c_while_drawing_leaves_the_previous_files(previous, monkeypatch):
    path, out, files = previous

    def ctrl_c(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "write_all", ctrl_c)
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--top", "2"]) == 130
    assert snapshot(out) == files
    assert leftovers(out) == []


def test_a_failed_write_leaves_the_previous_files(previous, monkeypatch, capsys):
    path, out, files = previous

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device", "result.json")

    monkeypatch.setattr(cli, "write_json_atomic", full_disk)
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet"]) == 2
    assert "No space left" in capsys.readouterr().err
    assert snapshot(out) == files
    assert leftovers(out) == []


def test_a_new_run_replaces_the_folder_as_a_whole(previous):
    path, out, files = previous
    (out / "notes.txt").write_text("mine")  # not graspopt's: refused, unless --into-existing, then left as it is
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--no-figures"]) == 2
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--no-figures",
                     "--into-existing"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "result.json"], "no old figure beside the new result"
    assert (out / "notes.txt").read_text() == "mine"
    assert leftovers(out) == []


def test_out_may_be_the_current_folder_only_if_it_holds_nothing_else(tmp_path, monkeypatch, capsys):
    path = small_toml(tmp_path)
    monkeypatch.chdir(tmp_path)  # holds the scenario file
    assert cli.main(["solve", str(path), "--out", ".", "--quiet"]) == 2
    assert "--out" in capsys.readouterr().err and path.exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.chdir(empty)
    assert cli.main(["solve", str(path), "--out", ".", "--quiet", "--no-figures"]) == 0
    assert sorted(p.name for p in empty.iterdir()) == ["result.json"]


def test_a_second_solve_into_a_locked_folder_refuses(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = tmp_path / "out"
    with open(tmp_path / ".out.lock", "a") as held:  # as a running solve holds it
        fcntl.flock(held.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        assert cli.main(["solve", str(path), "--out", str(out), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert "another graspopt run" in err and str(out) in err
        assert not out.exists() and leftovers(out) == []
    assert cli.main(["solve", str(path), "--out", str(out), "--quiet", "--no-figures"]) == 0


def test_two_concurrent_solves_one_refuses(tmp_path):
    """Two real processes: while the first holds the lock, the second exits 2."""
    path = REPO_CASE1 = Path(__file__).resolve().parents[1] / "examples" / "paper-case1.toml"
    out = tmp_path / "out"
    env = dict(os.environ, MPLBACKEND="Agg")
    first = subprocess.Popen([sys.executable, "-m", "graspopt", "solve", str(REPO_CASE1), "--out", str(out),
                              "--threads", "1", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=env)
    # The staging folder appears once the first holds the lock (trying the lock here could take it from the first).
    deadline = time.monotonic() + 120
    held = False
    while not held and first.poll() is None and time.monotonic() < deadline:
        held = out.is_dir() and any(p.name.startswith(".graspopt-new-") for p in out.iterdir())
        time.sleep(0.01)
    if not held:
        first.communicate()
        pytest.skip("the first solve ended before the second could start")
    second = subprocess.run([sys.executable, "-m", "graspopt", "solve", str(path), "--out", str(out), "--quiet"],
                            capture_output=True, text=True, env=env, timeout=600)
    _, err1 = first.communicate(timeout=600)
    assert second.returncode == 2 and "another graspopt run" in second.stderr, second.stderr
    assert first.returncode == 0, err1
    assert (out / "result.json").exists() and leftovers(out) == []
