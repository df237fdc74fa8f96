"""Issue 24, case 17: `scripts/slurm_one_node.sh stop` ends the daemons it started (their pid
files) and no other process of the same name (it used `pkill -x slurmctld/slurmd/munged`)."""

import os
import shutil
import subprocess
import time

from workflow_copies import ROOT

SCRIPT = ROOT / "scripts" / "slurm_one_node.sh"


def daemon(folder, name):
    """A stand-in daemon: `sleep` under the daemon's name, in a session of its own."""
    program = folder / name
    shutil.copy(shutil.which("sleep"), program)
    return subprocess.Popen([str(program), "300"], start_new_session=True)


def test_stop_ends_its_own_daemons_only(tmp_path):
    bin_dir, state = tmp_path / "bin", tmp_path / "state"
    bin_dir.mkdir()
    state.mkdir()
    (bin_dir / "scontrol").write_text("#!/bin/sh\nexit 0\n")
    (bin_dir / "scontrol").chmod(0o755)
    own = {name: daemon(bin_dir, name) for name in ("slurmctld", "slurmd")}
    stranger = {name: daemon(tmp_path, name) for name in ("slurmd", "munged")}
    for name, process in own.items():
        (state / f"{name}.pid").write_text(f"{process.pid}\n")
    (state / "munged.pid").write_text("999999999\n")  # a stale pid file: no such process
    env = {
        **os.environ,
        "PATH": f"{bin_dir}:{os.environ['PATH']}",
        "SLURM_ONE_NODE_CONF_DIR": str(tmp_path / "conf"),
        "SLURM_ONE_NODE_STATE_DIR": str(state),
    }
    try:
        done = subprocess.run(
            ["bash", str(SCRIPT), "stop"], env=env, capture_output=True, text=True, timeout=60
        )
        assert done.returncode == 0, done.stderr
        for process in own.values():
            assert process.wait(timeout=30) is not None
        time.sleep(0.2)
        assert all(process.poll() is None for process in stranger.values())
        assert not list(state.iterdir())
    finally:
        for process in (*own.values(), *stranger.values()):
            process.kill()
            process.wait()


def test_the_script_kills_nothing_by_name():
    text = SCRIPT.read_text()
    assert "pkill" not in text and "killall" not in text
