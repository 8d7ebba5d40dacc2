"""What graspopt may write, replace and remove (issue 24, "Data loss and destruction").

graspopt replaces or removes only its own result files in --out (result.json and the figures, known by
name) and never enters anything else there; a folder holding other files is refused as --out unless
--into-existing. --values and diagnose --json write only regular files that are not the run's own.
--out through a symlink keeps the link and locks the real folder. Every output path is checked before
any work. evaluate --out is staged and locked as solve's is. SIGTERM leaves no staging folder, and the
next run removes one that a killed run left.

The destructive cases use only nodes, FIFOs, sockets and mounts that the test makes in its own tmp_path,
never the machine's /dev."""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import signal
import socket
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from graspopt import cli, figures
from test_cli import small_toml

REPO = Path(__file__).resolve().parents[1]
FAST = ["--threads", "1", "--quiet", "--no-figures"]
EVALUATE = ["--base", "0.01", "-0.065", "--points", "12", "29", "--quiet"]
PREVIOUS = {"result.json": b'{"previous": "run"}\n', "grasp.png": b"old grasp", "base_map.png": b"old map",
            "worst_case.png": b"old worst case"}


def previous(out: Path) -> Path:
    """A previous run's files in out (graspopt's by name; their content marks them as the old ones)."""
    out.mkdir(parents=True, exist_ok=True)
    for name, data in PREVIOUS.items():
        (out / name).write_bytes(data)
    return out


def tree(folder: Path) -> dict:
    """Everything under folder, entering subfolders and mounts: kind, permissions and content (or link target)."""
    found = {}
    for top, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = Path(top) / name
            st = os.lstat(p)
            rel = str(p.relative_to(folder))
            if stat.S_ISLNK(st.st_mode):
                found[rel] = ("link", os.readlink(p))
            elif stat.S_ISREG(st.st_mode):
                found[rel] = ("file", stat.S_IMODE(st.st_mode), p.read_bytes())
            else:
                found[rel] = (stat.S_IFMT(st.st_mode), stat.S_IMODE(st.st_mode))
    return found


def user_files(out: Path) -> None:
    """The user's own things in --out: a note, a folder of data, a read-only folder of read-only files."""
    (out / "notes.txt").write_text("mine")
    (out / "data").mkdir()
    for i in range(3):
        (out / "data" / f"run{i}.csv").write_text(f"{i}\n")
    ro = out / "readonly"
    ro.mkdir()
    for i in range(3):
        (ro / f"keep{i}.txt").write_text("keep")
        (ro / f"keep{i}.txt").chmod(0o444)
    ro.chmod(0o555)


def staging(out: Path) -> list:
    """Staging folders of a run, inside --out or (as graspopt made them before issue 24) beside it."""
    inside = [p.name for p in out.iterdir() if p.name.startswith(".graspopt-new-")] if out.is_dir() else []
    beside = [p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.new-")]
    return sorted(inside + beside)


def solve(path, out, *more) -> int:
    return cli.main(["solve", str(path), "--out", str(out), *FAST, *map(str, more)])


def evaluate(path, out, *more) -> int:
    return cli.main(["evaluate", str(path), *EVALUATE, "--out", str(out), *map(str, more)])


def held_lock(path: Path):
    """The lock file held as a running graspopt holds it."""
    f = open(path, "a")
    fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    return f


def failing_figures(monkeypatch, name: str) -> None:
    """figures.<name> writes a truncated grasp.png, then the disk is full."""
    def full_disk(loaded, result, out_dir, *args, **kwargs):
        (Path(out_dir) / "grasp.png").write_bytes(b"trunc")
        raise OSError(28, "No space left on device", str(Path(out_dir) / "grasp.png"))
    monkeypatch.setattr(figures, name, full_disk)


# ------------------------------------------------------------- --out: only graspopt's own files
@pytest.mark.parametrize("command", [solve, evaluate], ids=["solve", "evaluate"])
def test_a_folder_with_other_files_is_refused_as_out(tmp_path, capsys, command):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    user_files(out)
    before = tree(out)
    assert command(path, out) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "notes.txt" in err and "--into-existing" in err and "Traceback" not in err
    assert tree(out) == before and staging(out) == []


def test_into_existing_leaves_every_other_file_as_it_was(tmp_path, monkeypatch):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    user_files(out)
    before = tree(out)
    failing_figures(monkeypatch, "write_all")  # a failed run: nothing changes at all
    assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--into-existing"]) == 2
    assert tree(out) == before and staging(out) == []
    monkeypatch.undo()
    assert solve(path, out, "--into-existing") == 0  # a finished one: ours replaced, the old figures removed
    after = tree(out)
    mine = {k: v for k, v in before.items() if k.split("/")[0] not in PREVIOUS}
    assert {k: v for k, v in after.items() if k.split("/")[0] not in PREVIOUS} == mine
    assert set(after) - set(mine) == {"result.json"}
    assert json.loads((out / "result.json").read_text())["status"] == "optimal"


def test_a_mount_point_inside_out_is_never_entered(tmp_path, monkeypatch):
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a tmpfs needs root and mount(8)")
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    mnt = out / "mnt"
    mnt.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mnt)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    try:
        for i in range(20):
            (mnt / f"file{i}.txt").write_text(f"on the mount {i}")
            (out / f"mine{i}.txt").write_text(f"beside the mount {i}")
        user_files(out)
        before = tree(out)
        assert solve(path, out) == 2  # other files: refused
        assert tree(out) == before
        failing_figures(monkeypatch, "write_all")
        assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", "--into-existing"]) == 2
        assert tree(out) == before
        monkeypatch.undo()
        assert solve(path, out, "--into-existing") == 0
        after = tree(out)
        assert all(after[k] == v for k, v in before.items() if k.split("/")[0] not in PREVIOUS)
        assert os.path.ismount(mnt)
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


@pytest.mark.parametrize("kind", ["folder", "symlink"])
def test_a_result_name_that_is_not_a_file_of_graspopt_is_refused(tmp_path, capsys, kind):
    """A folder named grasp.png, a result.json that links to the user's file: refused, even with --into-existing."""
    path = small_toml(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    theirs = tmp_path / "mine.json"
    theirs.write_text('{"mine": 1}')
    if kind == "folder":
        name = "grasp.png"
        (out / name).mkdir()
        (out / name / "photo.jpg").write_bytes(b"photo")
    else:
        name = "result.json"
        (out / name).symlink_to(theirs)
    before = tree(out)
    for flags in ([], ["--into-existing"]):
        assert cli.main(["solve", str(path), "--out", str(out), "--threads", "1", "--quiet", *flags]) == 2
        err = capsys.readouterr().err
        assert "--out" in err and name in err
        assert tree(out) == before and theirs.read_text() == '{"mine": 1}'


# ------------------------------------------------------------- --values and diagnose --json: regular files only
KINDS = ["character device", "FIFO", "socket", "folder"]


def make_node(path: Path, kind: str):
    """A private node of this kind at path (a socket is returned, to be closed by the caller)."""
    if kind == "character device":  # /dev/null's numbers, on a node of the test's own
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    elif kind == "FIFO":
        os.mkfifo(path)
    elif kind == "socket":
        s = socket.socket(socket.AF_UNIX)
        here = os.getcwd()
        os.chdir(path.parent)  # a relative name: a socket's path has a length limit that tmp_path may pass
        try:
            s.bind(path.name)
        finally:
            os.chdir(here)
        return s
    else:
        path.mkdir()
    return None


def kind_of(path: Path) -> str:
    mode = os.lstat(path).st_mode
    return {stat.S_IFCHR: "character device", stat.S_IFIFO: "FIFO", stat.S_IFSOCK: "socket",
            stat.S_IFDIR: "folder", stat.S_IFREG: "regular file"}[stat.S_IFMT(mode)]


@pytest.mark.parametrize("kind", KINDS)
def test_values_is_written_only_as_a_regular_file(tmp_path, capsys, kind):
    path = small_toml(tmp_path)
    target, out = tmp_path / "target", tmp_path / "out"
    sock = make_node(target, kind)
    try:
        assert solve(path, out, "--values", target) == 2
    finally:
        if sock is not None:
            sock.close()
    err = capsys.readouterr().err
    assert "--values" in err and kind in err and str(target) in err and "Traceback" not in err
    assert kind_of(target) == kind
    assert not out.exists(), "checked before any work"


@pytest.mark.parametrize("kind", KINDS)
def test_diagnose_json_is_written_only_as_a_regular_file(tmp_path, capsys, kind):
    path = small_toml(tmp_path)
    target = tmp_path / "target"
    sock = make_node(target, kind)
    try:
        assert cli.main(["diagnose", str(path), "--json", str(target)]) == 2
    finally:
        if sock is not None:
            sock.close()
    err = capsys.readouterr().err
    assert "--json" in err and kind in err and str(target) in err
    assert kind_of(target) == kind


def test_an_existing_regular_file_is_replaced(tmp_path):
    path = small_toml(tmp_path)
    table, report = tmp_path / "values.csv", tmp_path / "diag.json"
    table.write_text("old")
    report.write_text("old")
    assert solve(path, tmp_path / "out", "--values", table) == 0
    assert table.read_text().startswith("index,")
    assert cli.main(["diagnose", str(path), "--json", str(report)]) in (0, 1)
    assert "tracks" in json.loads(report.read_text())


@pytest.mark.parametrize("name", ["result.json", "grasp.png"])
def test_values_may_not_be_a_file_of_the_run(tmp_path, capsys, name):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    before = tree(out)
    link = tmp_path / "values.csv"
    link.symlink_to(out / name)
    for target, flags in ((out / name, []), (out / name, ["--into-existing"]), (link, [])):
        assert solve(path, out, "--values", target, *flags) == 2
        err = capsys.readouterr().err
        assert "--values" in err and name in err
        assert tree(out) == before, "checked before any work"
    assert link.is_symlink()


def test_values_may_not_be_the_scenario_file(tmp_path, capsys):
    path = small_toml(tmp_path)
    text = path.read_text()
    assert solve(path, tmp_path / "out", "--values", path) == 2
    assert "--values" in capsys.readouterr().err and path.read_text() == text
    assert cli.main(["diagnose", str(path), "--json", str(path)]) == 2
    assert "--json" in capsys.readouterr().err and path.read_text() == text


def test_values_inside_out_needs_into_existing(tmp_path, capsys):
    """A CSV in --out would make it a folder holding files that are not graspopt's."""
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    before = tree(out)
    assert solve(path, out, "--values", out / "values.csv") == 2
    assert "--into-existing" in capsys.readouterr().err and tree(out) == before
    assert solve(path, out, "--values", out / "values.csv", "--into-existing") == 0
    assert (out / "values.csv").read_text().startswith("index,")


def test_values_through_a_symlink_keeps_the_link(tmp_path):
    path = small_toml(tmp_path)
    real, link = tmp_path / "real.csv", tmp_path / "link.csv"
    real.write_text("old")
    link.symlink_to(real.name)
    assert solve(path, tmp_path / "out", "--values", link) == 0
    assert link.is_symlink() and os.readlink(link) == real.name
    assert real.read_text().startswith("index,")


def test_values_is_checked_before_out_is_replaced(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    before = tree(out)
    (tmp_path / "a-folder").mkdir()
    assert solve(path, out, "--values", tmp_path / "a-folder") == 2
    assert "--values" in capsys.readouterr().err
    assert tree(out) == before


# ------------------------------------------------------------- --out through a symlink
def test_out_through_a_symlink_keeps_the_link_and_locks_the_real_folder(tmp_path, capsys):
    path = small_toml(tmp_path)
    real = previous(tmp_path / "real")
    link = tmp_path / "link"
    link.symlink_to(real.name)
    before = tree(real)
    lock = held_lock(tmp_path / ".real.lock")  # a run writing the real folder
    try:
        assert solve(path, link) == 2
        assert "another graspopt run" in capsys.readouterr().err
        assert link.is_symlink() and tree(real) == before
    finally:
        lock.close()
    assert solve(path, link) == 0
    assert link.is_symlink() and os.readlink(link) == real.name
    assert sorted(p.name for p in real.iterdir()) == ["result.json"]
    assert json.loads((real / "result.json").read_text())["status"] == "optimal"
    assert staging(real) == [] and staging(link) == []


# ------------------------------------------------------------- evaluate --out: staged and locked as solve's
def test_evaluate_out_leaves_no_figure_of_a_previous_solve(tmp_path):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    assert evaluate(path, out) == 0
    assert sorted(p.name for p in out.iterdir()) == ["grasp.png", "result.json", "worst_case.png"]
    assert (out / "grasp.png").read_bytes() != PREVIOUS["grasp.png"]
    assert json.loads((out / "result.json").read_text())["status"] == "optimal"


def test_evaluate_out_is_locked(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    before = tree(out)
    lock = held_lock(tmp_path / ".out.lock")
    try:
        assert evaluate(path, out, "--no-figures") == 2
        assert "another graspopt run" in capsys.readouterr().err
        assert tree(out) == before
    finally:
        lock.close()


def test_a_failed_evaluate_leaves_the_previous_files(tmp_path, monkeypatch, capsys):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    before = tree(out)
    failing_figures(monkeypatch, "write_evaluation")
    assert evaluate(path, out) == 2
    assert "No space left" in capsys.readouterr().err
    assert tree(out) == before and staging(out) == []


# ------------------------------------------------------------- SIGTERM, and what a killed run left
def test_sigterm_leaves_no_staging_folder(tmp_path):
    out = previous(tmp_path / "out")
    before = tree(out)
    # Case II by exhaustive search takes minutes: the signal comes during the search.
    p = subprocess.Popen([sys.executable, "-m", "graspopt", "solve", str(REPO / "examples/paper-case2.toml"),
                          "--out", str(out), "--threads", "1", "--no-figures", "--exhaustive"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ, MPLBACKEND="Agg"))
    deadline = time.monotonic() + 120
    while not staging(out) and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    if p.returncode == 0:
        pytest.skip("the solve ended before the signal")
    assert p.returncode == 128 + signal.SIGTERM, (p.returncode, err)
    assert "Traceback" not in err and "terminated" in err
    assert staging(out) == [] and tree(out) == before


def test_the_next_run_removes_a_stale_staging_folder(tmp_path, capsys):
    path = small_toml(tmp_path)
    out = previous(tmp_path / "out")
    stale = out / ".graspopt-new-k2j4h5g6"  # what a run killed with SIGKILL leaves
    stale.mkdir()
    (stale / "result.json").write_text("{}")
    (stale / ".result.json.x1y2.tmp").write_text("{")
    legacy = tmp_path / ".out.new-a1b2c3d4"  # the same, from before issue 24 (beside --out)
    legacy.mkdir()
    (legacy / "grasp.png").write_bytes(b"x")
    entered = tmp_path / ".out.new-zzzzzzzz"  # holds a folder: graspopt never made one, so leaves it
    (entered / "sub").mkdir(parents=True)
    (entered / "sub" / "theirs.txt").write_text("theirs")
    lock = held_lock(tmp_path / ".out.lock")
    try:  # while a run holds the lock, its staging folder is not stale
        assert solve(path, out) == 2
        assert stale.exists() and legacy.exists()
    finally:
        lock.close()
    assert solve(path, out) == 0
    assert not stale.exists() and not legacy.exists()
    assert (entered / "sub" / "theirs.txt").read_text() == "theirs"
    assert sorted(p.name for p in out.iterdir()) == ["result.json"]
