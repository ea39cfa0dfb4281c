"""Nothing lost, nothing torn: atomic files, one writer per output folder, exit codes.

Every file rotorlab writes appears complete or not at all (rotorlab.output.files); a second
process writing to a folder in use gets one line naming the holder (exit 2); an output
that cannot be written exits 3 with one line; Ctrl-C exits 130; ``--debug`` adds the
traceback.
"""

from __future__ import annotations

import errno
import os
import subprocess
import sys
import time
from pathlib import Path
from unittest import mock

import numpy as np
import pytest

from rotorlab.errors import InputError, OutputError
from rotorlab.output.files import LOCK_NAME, OutputLock, atomic_path, write_text
from subprocess_env import cli_env, invoke

SHORT = """\
name = "short"
vehicle = "quadsim-plus"
dt_s = 0.001
duration_s = 0.3

[initial]
phi_deg = 5.0
rotor_speed = "hover"

[controller]
type = "quadsim-pid"

[commands]
z_m = 0.5
"""


def _scenario(folder: Path, text: str = SHORT) -> Path:
    p = folder / "short.toml"
    p.write_text(text)
    return p


def _no_temporaries(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if ".tmp" in p.name]


# ------------------------------------------------------------------ atomic files


def test_atomic_path_renames_only_when_complete(tmp_path: Path) -> None:
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half a ta")
        raise RuntimeError("the writer failed")
    assert target.read_text() == "old\n"
    assert _no_temporaries(tmp_path) == []
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".csv" and tmp != target
        tmp.write_text("new\n")
        assert target.read_text() == "old\n"  # not visible until the block ends
    assert target.read_text() == "new\n"
    assert _no_temporaries(tmp_path) == []


def test_a_full_disk_is_an_output_error_naming_the_file(tmp_path: Path) -> None:
    target = tmp_path / "x.json"
    full = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    with mock.patch("rotorlab.output.files.os.replace", side_effect=full), pytest.raises(OutputError) as err:
        write_text(target, "{}")
    assert str(target) in str(err.value) and "No space left" in str(err.value)
    assert not target.exists() and _no_temporaries(tmp_path) == []


def test_run_that_cannot_write_exits_3_and_keeps_the_old_result(tmp_path: Path) -> None:
    out = tmp_path / "out"
    scenario = _scenario(tmp_path)
    assert invoke("run", scenario, "--out", out, "--no-plots").exit_code == 0
    before = (out / "result.csv").read_bytes()
    full = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    with mock.patch("rotorlab.output.files.os.replace", side_effect=full):
        res = invoke("run", scenario, "--out", out, "--no-plots")
    assert res.exit_code == 3, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "No space left" in lines[0], res.stderr
    assert "Traceback" not in res.output
    assert (out / "result.csv").read_bytes() == before
    assert _no_temporaries(out) == []


def test_debug_adds_the_traceback(tmp_path: Path) -> None:
    full = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    with mock.patch("rotorlab.output.files.os.replace", side_effect=full):
        res = invoke("--debug", "run", _scenario(tmp_path), "--out", tmp_path / "out", "--no-plots")
    assert res.exit_code == 3
    assert "Traceback" in res.stderr and res.stderr.strip().splitlines()[-1].startswith("error: ")


def test_ctrl_c_exits_130_with_one_line(tmp_path: Path) -> None:
    with mock.patch("rotorlab.sim.simulate.simulate", side_effect=KeyboardInterrupt):
        res = invoke("run", _scenario(tmp_path), "--out", tmp_path / "out", "--no-plots")
    assert res.exit_code == 130
    assert res.stderr.strip() == "interrupted"


# ------------------------------------------------------------------ one writer per folder


def test_a_folder_in_use_is_refused_naming_the_holder(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with OutputLock(out, "rotorlab run other.toml"):
        res = invoke("run", _scenario(tmp_path), "--out", out, "--no-plots")
        assert res.exit_code == 2, res.output
        lines = res.stderr.strip().splitlines()
        assert len(lines) == 1 and "in use by 'rotorlab run other.toml'" in lines[0], res.stderr
        assert f"process {os.getpid()}" in lines[0]
        assert not (out / "result.csv").exists()
    assert invoke("run", _scenario(tmp_path), "--out", out, "--no-plots").exit_code == 0  # released


def test_lock_is_released_on_error_and_reentrant_after(tmp_path: Path) -> None:
    with pytest.raises(ValueError), OutputLock(tmp_path, "a"):
        raise ValueError
    with OutputLock(tmp_path, "b"), pytest.raises(InputError), OutputLock(tmp_path, "c"):
        pass
    assert (tmp_path / LOCK_NAME).exists()


def test_two_processes_on_one_folder_never_tear_a_file(tmp_path: Path) -> None:
    """Two real `rotorlab run` processes started together on one --out: each finishes or is
    refused with one line (exit 2); result.csv is always whole."""
    out = tmp_path / "out"
    scenario = _scenario(tmp_path)
    exe = Path(sys.executable).parent / "rotorlab"
    cmd = [str(exe)] if exe.is_file() else [sys.executable, "-m", "rotorlab.cli"]
    args = [*cmd, "run", str(scenario), "--out", str(out), "--no-plots"]
    procs = [subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=cli_env())
             for _ in range(2)]  # fmt: skip
    codes = []
    for p in procs:
        _, err = p.communicate(timeout=600)
        codes.append(p.returncode)
        if p.returncode == 2:
            assert len(err.strip().splitlines()) == 1 and "in use by 'rotorlab run" in err, err
        else:
            assert p.returncode == 0, err
    assert 0 in codes
    lines = (out / "result.csv").read_text().splitlines()
    widths = {len(line.split(",")) for line in lines}
    assert len(widths) == 1 and len(lines) == 302, (widths, len(lines))
    data = np.loadtxt(out / "result.csv", delimiter=",", skiprows=1)
    assert np.all(np.isfinite(data))


def test_ctrl_c_mid_flight_writes_the_rows_flown(tmp_path: Path) -> None:
    """Ctrl-C while the kernel flies (the waiting thread gets KeyboardInterrupt): the kernel
    stops at its next check, run writes the rows flown so far and exits 130."""
    from concurrent.futures import ThreadPoolExecutor

    class CtrlCWhileWaiting(ThreadPoolExecutor):
        def submit(self, fn, *args, **kwargs):
            super().submit(fn, *args, **kwargs)  # the flight runs on

            class Waiting:
                def result(self) -> None:
                    time.sleep(0.5)
                    raise KeyboardInterrupt

            return Waiting()

    long = SHORT.replace("duration_s = 0.3", "duration_s = 20000.0")  # 2e7 steps: seconds of flight
    long = long.replace('type = "quadsim-pid"', 'type = "quadsim-pid"\nrate_hz = 100.0')
    long += "\n[output]\nevery = 1000\n"
    scenario = _scenario(tmp_path, long)
    (tmp_path / "warm").mkdir()
    short = long.replace("20000.0", "0.3")
    warm = invoke("run", _scenario(tmp_path / "warm", short), "--out", tmp_path / "w")
    assert warm.exit_code == 0, warm.output  # the shape compiled before the timed wait
    with mock.patch("rotorlab.sim.threads._pool", lambda k: CtrlCWhileWaiting(max_workers=k)):
        res = invoke("run", scenario, "--out", tmp_path / "out", "--no-plots")
    assert res.exit_code == 130, res.output
    line = res.stderr.strip().splitlines()[-1]
    assert line.startswith("interrupted at t = ") and f"to {tmp_path / 'out'}/" in line, line
    rows = np.loadtxt(tmp_path / "out" / "result.csv", delimiter=",", skiprows=1, ndmin=2)
    assert 1 <= len(rows) < 20001 and np.all(np.isfinite(rows)), len(rows)


def test_a_short_flight_is_flown_on_the_calling_thread_and_a_ctrl_c_in_it_keeps_every_row(
        tmp_path: Path) -> None:  # fmt: skip
    """A flight of one slice and few steps is flown on the calling thread (no worker is asked
    for it); a Ctrl-C that arrives while it flies is raised as it returns, and the run
    still ends as an interruption holding every row (all of them flown)."""
    from rotorlab.scenario.build import load_scenario
    from rotorlab.sim import codegen, threads
    from rotorlab.sim import simulate as sim

    scenario = load_scenario(_scenario(tmp_path))
    assert scenario.n_steps <= threads.INLINE_VEHICLE_STEPS
    whole = sim.simulate(scenario)  # compiles the shape
    real = codegen.kernel_module(*scenario.kernel_shape)

    class CtrlCAsItEnds:
        LANES = real.LANES

        @staticmethod
        def run(*args):
            real.run(*args)
            raise KeyboardInterrupt  # as a Ctrl-C pressed meanwhile is raised when it returns

    def no_worker(k: int):
        raise AssertionError("a short flight asked for a worker thread")

    with mock.patch.object(threads, "_pool", no_worker):
        assert np.array_equal(sim.simulate(scenario).state, whole.state)
        with mock.patch.object(codegen, "kernel_module", lambda *shape: CtrlCAsItEnds):
            with pytest.raises(sim.Interrupted) as stop:
                sim.simulate(scenario)
    result = stop.value.result
    assert result is not None and len(result.t) == scenario.n_steps + 1
    assert np.array_equal(result.state, whole.state) and np.array_equal(result.rotor_speed, whole.rotor_speed)


def test_a_writer_refused_before_the_holder_wrote_its_name_waits_for_it(tmp_path: Path) -> None:
    """The holder writes who it is just after taking the lock: a writer refused in between
    reads it again rather than answering 'another rotorlab process'."""
    import threading

    from rotorlab.output import files

    real_write = files.json.dumps

    def slow_dumps(*args, **kwargs):
        time.sleep(0.3)  # the holder has the lock but has not written its name yet
        return real_write(*args, **kwargs)

    with mock.patch.object(files.json, "dumps", side_effect=slow_dumps):
        holder = OutputLock(tmp_path, "rotorlab run holder.toml")
        t = threading.Thread(target=holder.__enter__)
        t.start()
        time.sleep(0.1)
        with pytest.raises(InputError, match="in use by 'rotorlab run holder.toml'"):
            with OutputLock(tmp_path, "rotorlab run second.toml"):
                pass
        t.join()
    holder.__exit__(None, None, None)
