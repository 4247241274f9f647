"""Files written whole or not at all, and destinations checked first (issue 9, items 1, 7, 8).

Independent checks: the file system itself (stat modes, inode numbers, directory listings,
exit statuses of killed processes), not rubsim's own account of what it wrote.
"""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rubsim import atomic
from rubsim.atomic import (
    atomic_dir,
    atomic_path,
    check_output_dir,
    check_output_file,
    remove_stale_parts,
    save_with_fallback,
    write_text_atomic,
)
from rubsim.errors import OutputPathError

ROOT = Path(__file__).resolve().parents[2]


def _parts(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".part"))


# -- destination checks ---------------------------------------------------------------------
@pytest.mark.parametrize(
    ("make", "given", "message"),
    [
        (lambda d: None, "", "empty"),
        (lambda d: None, ".", "is a folder"),
        (lambda d: (d / "sub").mkdir(), "sub", "is a folder"),
        (lambda d: None, "sub/", "is a folder"),
        (lambda d: (d / "f").write_text("x"), "f/run.nc", "is a file, not a folder"),
        (lambda d: (d / "f").write_text("x"), "f/deeper/run.nc", "is a file, not a folder"),
        (lambda d: None, "x" * 300 + ".nc", "at most 255"),
        (lambda d: os.mkfifo(d / "fifo"), "fifo", "FIFO"),
    ],
)
def test_bad_file_destinations_are_refused(tmp_path, monkeypatch, make, given, message):
    monkeypatch.chdir(tmp_path)
    make(tmp_path)
    with pytest.raises(OutputPathError, match=message):
        check_output_file(given, "--out")


def test_character_device_is_refused_and_left_alone():
    before = os.stat("/dev/null")
    with pytest.raises(OutputPathError, match="character device"):
        check_output_file("/dev/null")
    with pytest.raises(OutputPathError, match="character device"), atomic_path("/dev/null"):
        pass
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino


def test_read_only_folder_is_refused(tmp_path, monkeypatch):
    """A folder one cannot create files in (here: mkstemp fails as on a read-only mount)."""

    def refuse(*args, **kwargs):
        raise OSError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(atomic.tempfile, "mkstemp", refuse)
    with pytest.raises(OutputPathError, match="cannot write in .*Read-only file system"):
        check_output_file(tmp_path / "run.nc")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes in read-only folders")
def test_read_only_folder_by_mode(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    with pytest.raises(OutputPathError, match="cannot write in"):
        check_output_file(ro / "run.nc")


def test_good_destinations_pass_and_create_nothing(tmp_path):
    assert check_output_file(tmp_path / "new" / "deeper" / "run.nc").name == "run.nc"
    assert not (tmp_path / "new").exists()
    (tmp_path / "old.nc").write_text("old")
    assert check_output_file(tmp_path / "old.nc") == tmp_path / "old.nc"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.nc"]


def test_report_folder_checks(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "file").write_text("x")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("precious")
    (tmp_path / "old_report").mkdir()
    (tmp_path / "old_report" / "report.md").write_text("# old")
    (tmp_path / "old_report" / "symptoms.json").write_text("{}")
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "report.md").write_text("my own report")
    for given, message in [("", "empty"), (".", "folder of its own"), ("/", "folder of its own"),
                           ("file", "is a file"), ("mine", "not a rubsim report"),
                           ("file/rep", "is a file, not a folder"),
                           ("notes", "not a rubsim report")]:
        with pytest.raises(OutputPathError, match=message):
            check_output_dir(given)
    check_output_dir("old_report")
    check_output_dir("brand/new")
    check_output_dir("mine", replaced=False)  # figures added to a folder: fine


# -- what a replaced file keeps -------------------------------------------------------------
def test_replaced_file_keeps_its_mode(tmp_path):
    f = tmp_path / "secret.nc"
    f.write_text("old")
    f.chmod(0o600)
    write_text_atomic(f, "new")
    assert f.read_text() == "new"
    assert stat.S_IMODE(f.stat().st_mode) == 0o600


def test_new_file_gets_umask_mode(tmp_path):
    old = os.umask(0o027)
    try:
        write_text_atomic(tmp_path / "n.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "n.txt").stat().st_mode) == 0o640


def test_symlink_is_written_through(tmp_path):
    """The link stays a link; the file it points to gets the new content."""
    real = tmp_path / "store" / "real.nc"
    real.parent.mkdir()
    real.write_text("old")
    link = tmp_path / "link.nc"
    link.symlink_to(real)
    assert check_output_file(link) == real
    write_text_atomic(link, "new")
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() == "new"


def test_hard_link_keeps_old_content_with_a_warning(tmp_path):
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    a.write_text("old")
    os.link(a, b)
    with pytest.warns(UserWarning, match="1 other hard link"):
        write_text_atomic(a, "new")
    assert a.read_text() == "new" and b.read_text() == "old"


# -- failures and debris --------------------------------------------------------------------
def test_failed_write_leaves_target_and_no_part(tmp_path):
    f = tmp_path / "r.nc"
    f.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(f) as tmp:
        tmp.write_text("half")
        raise RuntimeError("disk on fire")
    assert f.read_text() == "old" and _parts(tmp_path) == []


def test_stale_parts_of_dead_writers_are_removed(tmp_path):
    """Parts of a dead process go on the next write; a live writer's part stays."""
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    dead_pid = int(dead.stdout)
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        (tmp_path / f".r.nc.{dead_pid}-abc.part").write_text("debris")
        (tmp_path / f".r.nc.{live.pid}-def.part").write_text("in progress")
        old_style = tmp_path / ".r.nc.k3j4h5g6.part"
        old_style.write_text("older rubsim")
        past = time.time() - 2 * atomic.STALE_AGE_S
        os.utime(old_style, (past, past))
        (tmp_path / f".other.nc.{dead_pid}-x.part").write_text("another target's")
        write_text_atomic(tmp_path / "r.nc", "new")
        assert _parts(tmp_path) == sorted([f".other.nc.{dead_pid}-x.part",
                                           f".r.nc.{live.pid}-def.part"])
        assert remove_stale_parts(tmp_path / "r.nc") == []
    finally:
        live.kill()
        live.wait()


_SLOW_SAVE = """
import sys, time
from pathlib import Path
from rubsim.atomic import atomic_path
target = Path(sys.argv[1])
with atomic_path(target) as tmp:
    tmp.write_text("half written")
    print(tmp, flush=True)
    time.sleep(30)
"""


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_signal_during_save_leaves_no_part_and_the_old_file(tmp_path, signum):
    target = tmp_path / "r.nc"
    target.write_text("the old result")
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_SAVE, str(target)],
                            stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    part = Path(proc.stdout.readline().strip())
    assert part.exists() and part.name.startswith(".r.nc.")
    proc.send_signal(signum)
    assert proc.wait(timeout=20) == -signum  # the signal still ends the process
    assert _parts(tmp_path) == []
    assert target.read_text() == "the old result"


_SLOW_REPORT = """
import sys, time
from pathlib import Path
from rubsim.atomic import atomic_dir
with atomic_dir(Path(sys.argv[1])) as new:
    (new / "report.md").write_text("# new")
    (new / "fig.png").write_text("new figure")
    print(new, flush=True)
    time.sleep(30)
"""


def test_killed_report_leaves_the_old_report_whole(tmp_path):
    rep = tmp_path / "rep"
    rep.mkdir()
    (rep / "report.md").write_text("# old")
    (rep / "old_fig.png").write_text("old figure")
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_REPORT, str(rep)],
                            stdout=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    staging = Path(proc.stdout.readline().strip())
    assert staging.parent == tmp_path and staging.is_dir()
    proc.terminate()
    assert proc.wait(timeout=20) == -signal.SIGTERM
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    assert sorted(p.name for p in rep.iterdir()) == ["old_fig.png", "report.md"]
    assert (rep / "report.md").read_text() == "# old"


def test_report_folder_is_swapped_whole(tmp_path):
    rep = tmp_path / "rep"
    rep.mkdir()
    (rep / "report.md").write_text("# old")
    (rep / "stale_fig.png").write_text("from the old report")
    with atomic_dir(rep) as new:
        (new / "report.md").write_text("# new")
    assert sorted(p.name for p in rep.iterdir()) == ["report.md"]
    assert (rep / "report.md").read_text() == "# new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]
    with pytest.raises(RuntimeError), atomic_dir(rep) as new:
        (new / "report.md").write_text("# half")
        raise RuntimeError("figure failed")
    assert (rep / "report.md").read_text() == "# new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_save_with_fallback_writes_beside_on_a_full_disk(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    wanted = tmp_path / "full" / "run.nc"

    def save(path):
        if Path(path).parent.name == "full":
            raise OSError(errno.ENOSPC, "No space left on device", str(path))
        write_text_atomic(path, "result")

    where, err = save_with_fallback(save, wanted)
    assert err.errno == errno.ENOSPC
    assert where.parent == tmp_path and where.name.startswith("rubsim-unsaved-run-")
    assert where.suffix == ".nc" and where.read_text() == "result"


_KILLED_SIMULATE = """
import sys, time
import rubsim.simulation.writer as writer
from rubsim.cli import app

real = writer.write_netcdf4

def slow(ds, path, *args, **kwargs):
    real(ds, path, *args, **kwargs)
    print(path, flush=True)
    time.sleep(30)

writer.write_netcdf4 = slow
app(["simulate", "two_disk", "--speed", "700", "--duration", "0.05", "--out", sys.argv[1]])
"""


def test_simulate_killed_while_saving_leaves_no_part(tmp_path):
    """`timeout`, SLURM, docker stop: SIGTERM while the results file is being written."""
    target = tmp_path / "r.nc"
    target.write_bytes(b"previous run")
    proc = subprocess.Popen([sys.executable, "-c", _KILLED_SIMULATE, str(target)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    part = Path(proc.stdout.readline().strip())
    assert part.parent == tmp_path and part.name.endswith(".part") and part.exists()
    proc.terminate()
    assert proc.wait(timeout=30) == -signal.SIGTERM
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc"]
    assert target.read_bytes() == b"previous run"


def test_forked_worker_does_not_remove_the_parents_parts(tmp_path):
    """A worker process forked during a report build (the paper's pool) that is terminated
    must not take the parent's staging folder with it."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    with atomic_dir(tmp_path / "rep") as staging:
        (staging / "report.md").write_text("# building")
        worker = ctx.Process(target=time.sleep, args=(30,))
        worker.start()
        time.sleep(0.2)
        worker.terminate()
        worker.join(10)
        assert worker.exitcode == -signal.SIGTERM
        assert (staging / "report.md").exists()
    assert (tmp_path / "rep" / "report.md").read_text() == "# building"
