"""`railcorr run` stopped by a signal, killed, and resumed (a real process, real signals): Ctrl-C
or SIGTERM keeps what was computed, marked interrupted, says how to continue and exits 130 or
143; `--resume DIR` after a stop or a `kill -9` at any moment gives the numbers of an
uninterrupted run, bitwise; a resume of another scenario, program version or a corrupt
checkpoint is refused in one line, exit status 2, nothing changed."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
from railcorr import checkpoint

# A single passage long enough to be stopped in flight (the bogie 1.2 -> 5 m on a 50 m tangent:
# ~0.17 s of track, ~43 000 steps, a few seconds), short outputs.
SCENARIO = """preset = "jin2006"
[curve]
tangent_length = 50.0
[corrugation]
kind = "none"
[numerics]
output_interval = 2e-4
output_interval_wear_zone = 2e-4
"""
RANGE = ("--start", "1.2", "--end", "5.0")


def cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True, **kw
    )


def start(*args):
    return subprocess.Popen(
        [sys.executable, "-m", "railcorr.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_for(path, proc, timeout=120.0):
    t0 = time.time()
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.time() - t0 < timeout, f"{path} did not appear"
        time.sleep(0.05)


def same_results(a, b):
    """Every variable and coordinate bitwise equal (attributes of wall time aside)."""
    with xr.open_dataset(a, engine="h5netcdf") as x, xr.open_dataset(b, engine="h5netcdf") as y:
        assert set(x.variables) == set(y.variables)
        for v in x.variables:
            assert x[v].dtype == y[v].dtype, v
            assert np.asarray(x[v]).tobytes() == np.asarray(y[v]).tobytes(), v
        wall = {"run_seconds", "start_seconds", "wear_seconds"}
        for k in set(x.attrs) | set(y.attrs):
            if k not in wall:
                assert np.array_equal(np.asarray(x.attrs.get(k)), np.asarray(y.attrs.get(k))), k


@pytest.fixture(scope="module")
def scen(tmp_path_factory):
    p = tmp_path_factory.mktemp("scen") / "long.toml"
    p.write_text(SCENARIO)
    return p


@pytest.fixture(scope="module")
def reference(scen, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "out"
    r = cli("run", str(scen), "-o", str(out), *RANGE)
    assert r.returncode == 0, r.stderr
    return out / "results.nc"


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_stops_the_passage_keeps_it_and_resume_gives_the_same_numbers(
    scen, reference, tmp_path, sig, code
):
    out = tmp_path / "out"
    p = start("run", str(scen), "-o", str(out), *RANGE)
    wait_for(out / checkpoint.NAME, p)
    # The checkpoint is written once the run's set-up is checked and its contact table built:
    # the passage then takes about a second; the signal comes in its first part.
    time.sleep(0.2)
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == code, (stdout, stderr)
    assert "Traceback" not in stderr
    name = signal.Signals(sig).name
    assert f"interrupted by {name}" in stdout
    assert f"railcorr run --resume {out}" in stdout
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        assert ds.attrs["interrupted"] == 1
        assert 0 < ds.sizes["time"]
        s_end = float(ds["distance"].values[-1])
    assert s_end < 5.0
    assert f"s = {s_end:.2f} m" in stdout
    assert not (out / "report.html").exists()
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0, r.stderr
    assert "resuming" in r.stdout and "runs again from its start" in r.stdout
    same_results(reference, out / "results.nc")
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0 and "nothing to resume" in r.stdout


@pytest.mark.slow
def test_kill_9_at_any_moment_then_resume_gives_the_same_numbers(scen, reference, tmp_path):
    out = tmp_path / "out"
    p = start("run", str(scen), "-o", str(out), *RANGE)
    wait_for(out / checkpoint.NAME, p)
    time.sleep(1.0)
    p.kill()
    p.communicate(timeout=30)
    assert p.returncode == -signal.SIGKILL
    r = cli("run", "--resume", str(out))
    assert r.returncode == 0, r.stderr
    same_results(reference, out / "results.nc")


@pytest.mark.slow
def test_resume_of_another_scenario_version_or_a_corrupt_checkpoint_is_refused(
    scen, reference, tmp_path
):
    out = reference.parent

    def refused(*args):
        before = {f: f.read_bytes() for f in out.iterdir() if f.is_file()}
        r = cli("run", *args)
        assert r.returncode == 2, (r.stdout, r.stderr)
        assert "Traceback" not in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
        after = {f: f.read_bytes() for f in out.iterdir() if f.is_file()}
        assert after == before  # nothing already computed lost or changed
        return r.stderr

    assert "another scenario" in refused("jin2006", "--resume", str(out))
    assert "curve.tangent_length" in refused("jin2006", "--resume", str(out))
    assert "was made --end 5 m, not --end 4 m" in refused("--resume", str(out), "--end", "4.0")
    assert "no run to resume" in refused("--resume", str(tmp_path))
    assert "single passage and an evolution" in refused("--resume", str(out), "--passages", "3")
    # another program version
    ck = checkpoint.read(out)
    good = checkpoint.path_in(out).read_bytes()
    try:
        ck.version = "0.0.1"
        checkpoint.write(out, ck)
        assert "written by railcorr 0.0.1" in refused("--resume", str(out))
        checkpoint.path_in(out).write_bytes(good[:-7])
        assert "corrupt checkpoint" in refused("--resume", str(out))
    finally:
        checkpoint.path_in(out).write_bytes(good)


def test_passages_must_be_at_least_one(scen, tmp_path):
    r = cli("run", str(scen), "-o", str(tmp_path), "--passages", "0")
    assert r.returncode == 2 and "must be at least 1" in r.stderr


@pytest.mark.skipif(os.name != "posix", reason="signals")
def test_the_stop_handler_exits_with_128_plus_the_signal():
    from railcorr.commands.stop import StopOnSignals

    # The handler in place before is put back (Python's default_int_handler in a terminal;
    # SIG_IGN when the tests were started in the background by a shell without job control,
    # or left so by an earlier test).
    before = signal.getsignal(signal.SIGINT)
    with StopOnSignals() as stop:
        assert signal.getsignal(signal.SIGINT) is not before
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.01)
        assert stop.requested and stop.name == "SIGINT" and stop.exit_code == 130
    assert signal.getsignal(signal.SIGINT) is before
