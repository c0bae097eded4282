"""A user's files are sacred: what railexu writes, replaces and refuses with --out (issue 9, class 1
and 7). Every writing command is pointed at a user's folder, the current folder, its parent, a file,
the empty path, a read-only folder and a finished sweep's folder: each is refused with exit status 2
and one line, and nothing of the user's changes, byte for byte."""
from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from railexu.cli import main
from railexu.defaults import default_scenario_path, harmonic_scenario_path
from railexu.export.folder import MARKER, atomic_folder, check_target, read_marker, write_marker
from tests.conftest import toml_text

REPO = Path(__file__).resolve().parents[1]


def short_scenario(folder: Path, name: str = "scenario.toml", duration: float = 0.005) -> Path:
    """The built-in single-wheel scenario over ``duration`` s, nonlinear contact only."""
    with open(harmonic_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    data["solver"]["duration"] = duration
    data["contact"]["model"] = "nonlinear"
    path = folder / name
    path.write_text(toml_text(data))
    return path


def user_files(folder: Path) -> None:
    """A user's working folder: a scenario, a study, a measured CSV, notes, a sub-folder of data."""
    folder.mkdir(parents=True, exist_ok=True)
    short_scenario(folder)
    (folder / "wheel.csv").write_text("position_m,radius_reduction_m\n0.0,0.0\n1.0,2e-5\n")
    (folder / "notes.txt").write_text("calibration of 3 March, do not lose\n")
    (folder / "data").mkdir(exist_ok=True)
    (folder / "data" / "run1.csv").write_bytes(b"t,F\n0,1\n" * 50)
    (folder / "study.toml").write_text('[study]\nbase = "scenario.toml"\nmetrics = ["max_contact_force_N"]\n'
                                       '[parameters]\n"vehicle.speed_kmh" = [80.0]\n')


def snapshot(folder: Path) -> dict[str, tuple]:
    """Every entry under ``folder``: its kind, permission bits and bytes (files)."""
    found = {}
    for path in sorted(folder.rglob("*")):
        info = path.lstat()
        content = path.read_bytes() if stat.S_ISREG(info.st_mode) else None
        found[path.relative_to(folder).as_posix()] = (stat.S_IFMT(info.st_mode), stat.S_IMODE(info.st_mode),
                                                      content)
    return found


def leftovers(folder: Path) -> list[str]:
    """railexu temporary or old folders (or files) anywhere under ``folder``."""
    return [p.relative_to(folder).as_posix() for p in folder.rglob("*")
            if ".railexu-tmp-" in p.name or ".railexu-old-" in p.name or p.name.endswith(".tmp")]


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture(scope="module")
def finished_sweep(tmp_path_factory) -> Path:
    """A finished one-case sweep's folder."""
    from railexu.study import load_study
    from railexu.sweep import run_study

    folder = tmp_path_factory.mktemp("finished")
    short_scenario(folder, "base.toml")
    (folder / "study.toml").write_text('[study]\nbase = "base.toml"\nmetrics = ["max_contact_force_N"]\n'
                                       '[parameters]\n"vehicle.speed_kmh" = [80.0]\n')
    run_study(load_study(folder / "study.toml"), folder / "sweep", progress=False)
    assert (folder / "sweep" / "results.csv").is_file()
    return folder / "sweep"


def commands(work: Path, out: str) -> dict[str, list[str]]:
    """Every command that writes, with ``--out out``, on inputs of ``work``."""
    scenario = str(work / "scenario.toml")
    return {
        "run": ["run", scenario, "--out", out],
        "profile": ["profile", scenario, "--out", out],
        "track": ["track", str(default_scenario_path()), "--out", out],
        "figures": ["figures", "--models", str(REPO / "models"), "--out", out],
        "validate": ["validate", "--fast", "--out", out],
        "sweep": ["sweep", str(work / "study.toml"), "--out", out],
    }


WRITING = ["run", "profile", "track", "figures", "validate", "sweep"]


# --------------------------------------------------------------------------------------------------
# refused targets: every writing command, nothing of the user's changes
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", WRITING)
@pytest.mark.parametrize("target,why", [
    ("data", "an existing folder railexu did not write"),
    (".", "the current folder"),
    ("..", "the current folder or a folder above it"),
    ("notes.txt", "an existing file"),
    ("", "an empty path"),
])
def test_a_user_target_is_refused_with_one_line_and_nothing_changes(tmp_path, monkeypatch, capsys,
                                                                     command, target, why):
    work = tmp_path / "project"
    user_files(work)
    argv = commands(work, target)[command]
    monkeypatch.chdir(work)
    before = snapshot(tmp_path)
    assert main(argv) == 2
    line = one_error_line(capsys.readouterr().err)
    assert line.startswith(f"railexu: error: --out = \"{target}\": ") and why in line, line
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("command", ["run", "profile", "track", "figures", "validate"])
def test_a_finished_sweep_folder_is_refused_by_every_other_command(finished_sweep, tmp_path, monkeypatch,
                                                                   capsys, command):
    user_files(tmp_path)
    monkeypatch.chdir(tmp_path)
    before = snapshot(finished_sweep)
    argv = commands(tmp_path, str(finished_sweep))[command] + ["--overwrite"]
    assert main(argv) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "a sweep's folder (railexu sweep)" in line and "does not replace one kind" in line, line
    assert snapshot(finished_sweep) == before


def test_a_sweep_into_a_run_folder_is_refused(tmp_path, monkeypatch, capsys):
    user_files(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "scenario.toml", "--out", "results"]) == 0
    before = snapshot(tmp_path)
    assert main(commands(tmp_path, "results")["sweep"]) == 2
    assert "a run results folder, not a sweep folder" in one_error_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_home_and_root_are_refused(tmp_path, monkeypatch, capsys):
    user_files(tmp_path)
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(tmp_path)
    for target, why in ((str(home), "the home folder"), ("~", "the home folder"), ("/", "the root folder")):
        assert main(["run", "scenario.toml", "--out", target]) == 2
        assert why in one_error_line(capsys.readouterr().err)


def test_a_symbolic_link_and_a_file_on_the_way_are_refused(tmp_path, monkeypatch, capsys):
    user_files(tmp_path)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "link").symlink_to(tmp_path / "data")
    before = snapshot(tmp_path)
    assert main(["run", "scenario.toml", "--out", "link"]) == 2
    assert "a symbolic link" in one_error_line(capsys.readouterr().err)
    assert main(["run", "scenario.toml", "--out", "notes.txt/results"]) == 2
    assert "notes.txt is a file, not a folder" in one_error_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def immutable(folder: Path) -> bool:
    """Make ``folder`` immutable (chattr +i): the tests run as root, for whom chmod does not stop
    writes; an immutable folder refuses new entries even to root."""
    if shutil.which("chattr") is None:
        return False
    return subprocess.run(["chattr", "+i", str(folder)], capture_output=True).returncode == 0


@pytest.mark.parametrize("command", WRITING)
def test_a_read_only_parent_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, capsys, command):
    user_files(tmp_path)
    locked = tmp_path / "locked"
    locked.mkdir()
    (locked / "keep.txt").write_text("mine\n")
    if os.geteuid() != 0:
        locked.chmod(0o555)
    elif not immutable(locked):
        pytest.skip("running as root without chattr +i: no way to make a folder read-only for root")
    try:
        monkeypatch.chdir(tmp_path)
        before = snapshot(tmp_path)
        assert main(commands(tmp_path, "locked/out")[command]) == 2
        line = one_error_line(capsys.readouterr().err)
        assert '--out = "' in line and 'locked/out"' in line and ("Permission denied" in line or "not permitted" in line), line
        assert snapshot(tmp_path) == before and leftovers(tmp_path) == []
    finally:
        subprocess.run(["chattr", "-i", str(locked)], capture_output=True)
        locked.chmod(0o755)


def test_sweep_out_at_a_file_is_one_line_from_the_command_line(tmp_path):
    user_files(tmp_path)
    commands(tmp_path, "notes.txt")
    before = snapshot(tmp_path)
    done = subprocess.run([sys.executable, "-m", "railexu", "sweep", "study.toml", "--out", "notes.txt"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert '--out = "notes.txt": an existing file' in one_error_line(done.stderr)
    assert snapshot(tmp_path) == before


def test_run_at_the_current_folder_from_the_command_line_keeps_everything(tmp_path):
    user_files(tmp_path)
    before = snapshot(tmp_path)
    done = subprocess.run([sys.executable, "-m", "railexu", "run", "scenario.toml", "--out", "."],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "the current folder" in one_error_line(done.stderr)
    assert snapshot(tmp_path) == before


# --------------------------------------------------------------------------------------------------
# what railexu writes and replaces
# --------------------------------------------------------------------------------------------------


def test_a_results_folder_carries_the_marker_listing_its_files(tmp_path, monkeypatch):
    short_scenario(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "scenario.toml", "--out", "results"]) == 0
    marker = json.loads((tmp_path / "results" / MARKER).read_text())
    assert marker["written_by"] == "railexu" and marker["kind"] == "run"
    assert "time_history.csv" in marker["files"] and "summary.json" in marker["files"]
    listed = sorted(p.relative_to(tmp_path / "results").as_posix()
                    for p in (tmp_path / "results").rglob("*") if p.name != MARKER)
    assert listed == marker["files"]


def test_a_railexu_folder_is_replaced_only_with_overwrite(tmp_path, monkeypatch, capsys):
    short_scenario(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "scenario.toml", "--out", "results"]) == 0
    first = snapshot(tmp_path / "results")
    assert main(["run", "scenario.toml", "--out", "results"]) == 2
    assert "pass --overwrite to replace it" in one_error_line(capsys.readouterr().err)
    assert snapshot(tmp_path / "results") == first
    short_scenario(tmp_path, duration=0.01)
    assert main(["run", "scenario.toml", "--out", "results", "--overwrite"]) == 0
    lines = (tmp_path / "results" / "time_history.csv").read_text().splitlines()
    assert len(lines) == 1 + 201  # the new run's 0.01 s stored at 20 kHz, not the old one's 0.005 s
    assert leftovers(tmp_path) == []


def test_a_railexu_folder_holding_a_users_file_is_never_replaced(tmp_path, monkeypatch, capsys):
    short_scenario(tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["profile", "scenario.toml", "--out", "results"]) == 0
    (tmp_path / "results" / "my_analysis.py").write_text("print('mine')\n")
    before = snapshot(tmp_path)
    assert main(["profile", "scenario.toml", "--out", "results", "--overwrite"]) == 2
    assert "'my_analysis.py', which railexu did not write" in one_error_line(capsys.readouterr().err)
    assert snapshot(tmp_path) == before


def test_a_failure_while_writing_leaves_the_old_folder_and_no_temporary(tmp_path):
    target = tmp_path / "results"
    with atomic_folder(target, "run") as work:
        (work / "a.txt").write_text("first\n")
    before = snapshot(tmp_path)
    with pytest.raises(RuntimeError, match="disk on fire"):
        with atomic_folder(target, "run", overwrite=True) as work:
            (work / "a.txt").write_text("half")
            raise RuntimeError("disk on fire")
    assert snapshot(tmp_path) == before and leftovers(tmp_path) == []


def test_an_interrupt_while_writing_leaves_no_temporary(tmp_path):
    from railexu.interrupts import Interrupted

    with pytest.raises(Interrupted):
        with atomic_folder(tmp_path / "results", "run") as work:
            (work / "a.txt").write_text("half")
            raise Interrupted(15)
    assert list(tmp_path.iterdir()) == []


def test_stale_temporaries_of_a_killed_railexu_are_removed_but_not_a_users_look_alike(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()  # a pid that has ended
    stale = tmp_path / f".results.railexu-tmp-{dead}-abcd"
    stale.mkdir()
    write_marker(stale, "run")
    (stale / "time_history.csv").write_text("half")
    look_alike = tmp_path / f".results.railexu-tmp-{dead}-user"
    look_alike.mkdir()
    (look_alike / "precious.txt").write_text("mine\n")  # no marker: not railexu's
    with atomic_folder(tmp_path / "results", "run") as work:
        (work / "a.txt").write_text("new\n")
    assert not stale.exists()
    assert (look_alike / "precious.txt").read_text() == "mine\n"


def test_folders_follow_the_umask_not_mkdtemp_0700(tmp_path):
    short_scenario(tmp_path)
    done = subprocess.run([sys.executable, "-c", "import os, sys; os.umask(0o002); "
                           "from railexu.cli import main; sys.exit(main(sys.argv[1:]))",
                           "run", "scenario.toml", "--out", "deep/results"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    for folder in (tmp_path / "deep", tmp_path / "deep" / "results"):
        assert stat.S_IMODE(folder.stat().st_mode) == 0o775, oct(folder.stat().st_mode)


def test_sweep_fresh_removes_only_what_railexu_wrote(tmp_path, monkeypatch):
    user_files(tmp_path)
    monkeypatch.chdir(tmp_path)
    argv = commands(tmp_path, "sweep")["sweep"]
    assert main(argv) == 0
    (tmp_path / "sweep" / "notes.txt").write_text("what I saw\n")
    (tmp_path / "sweep" / "journal" / "README").write_text("my index\n")
    record = tmp_path / "sweep" / "journal" / "case-0000.json"
    first = record.stat().st_mtime_ns
    assert main(argv) == 0 and record.stat().st_mtime_ns == first  # resumed: nothing to run
    assert main(argv + ["--fresh"]) == 0
    assert record.stat().st_mtime_ns != first  # the case ran again
    assert (tmp_path / "sweep" / "notes.txt").read_text() == "what I saw\n"
    assert (tmp_path / "sweep" / "journal" / "README").read_text() == "my index\n"
    assert read_marker(tmp_path / "sweep")["kind"] == "sweep"


def test_check_target_accepts_a_new_path_and_returns_it_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert check_target("new/results", "run") == tmp_path / "new" / "results"
    assert not (tmp_path / "new").exists()  # checking writes nothing
