"""The evolution loop of `railcorr run --passages N` (checkpoint after every passage, stop on a
signal between or inside passages, resume, gather) with a stand-in for the engine's
`_core.Evolution`: real passages of `_core.run_passage` plus a deterministic wear that depends on
the passages done. This checks the command's bookkeeping only; the engine's own evolution, with
real processes killed by real signals, is tests/test_evolution_run.py."""

import json
import os
import signal
import struct

import numpy as np
import pytest
import typer
import xarray as xr
from conftest import SMALL_TABLE, near_wear_zone, stand_in_for, wear_fields
from railcorr import _core, checkpoint
from railcorr.commands.run import run_command
from railcorr.errors import RailcorrError
from railcorr.evolution import WEAR_PROGRESS_EVERY
from rich.console import Console


@stand_in_for(_core.Evolution)
class StandIn:
    """_core.Evolution's API (its signatures: ``stand_in_for``) over real passages."""

    calls = []  # (passage, fraction) of every progress callback, for the tests
    signal_at = None  # (passage, call number): send SIGINT to this process there
    passages_done = 0

    def __init__(
        self, scenario_json, start=None, end=None, table=None, after_zone=None, shift_lead=None
    ):
        self.json, self.start, self.end, self.table = scenario_json, start, end, table

    @property
    def passages_represented(self):
        return self.passages_done

    @staticmethod
    def restore(
        scenario_json, data, start=None, end=None, table=None, after_zone=None, shift_lead=None
    ):
        if data[:4] != b"SIN1":
            raise RailcorrError("corrupt engine state")
        done, n = struct.unpack("<II", data[4:12])
        o = json.loads(data[12 : 12 + n])
        table = None if o["table"] is None else tuple(o["table"])
        e = StandIn(scenario_json, o["start"], o["end"], table)
        e.passages_done = done
        return e

    def checkpoint(self):
        o = json.dumps({"start": self.start, "end": self.end, "table": self.table}).encode()
        return b"SIN1" + struct.pack("<II", self.passages_done, len(o)) + o

    def run_passage(self, progress=None):
        k = self.passages_done + 1
        count = [0]

        def cb(f, s):
            count[0] += 1
            StandIn.calls.append((k, f))
            if StandIn.signal_at == (k, count[0]):
                os.kill(os.getpid(), signal.SIGINT)
            return progress(f, s) if progress else True

        r = dict(
            _core.run_passage(
                self.json,
                start=self.start,
                end=self.end,
                table=self.table,
                progress=cb,
                progress_every=WEAR_PROGRESS_EVERY,  # the wear engine's interval
            )
        )
        if r["interrupted"]:
            return r
        x = np.arange(2.55, 2.75, 0.8e-3)
        y = np.arange(-8e-3, 8.01e-3, 0.8e-3)
        w = 1e-7 * 0.9**k * (1 + 0.3 * np.cos(2 * np.pi * (x - 1e-4 * k) / 0.03))
        wear = np.repeat((w[:, None] * np.exp(-((y / 4e-3) ** 2)))[None], 4, axis=0)
        nk = 50
        z = np.ones((4, 2, nk))
        r.update(
            passage=k,
            passages_per_step=1,
            reused=False,
            wear_x=x,
            wear_y=y,
            zone_step_x=np.linspace(2.55, 2.75, nk),
            **wear_fields(
                x.size,
                y.size,
                nk,
                wear_depth=wear,
                rail_profile_change=wear[:2] * k,
                zone_time=z,
                zone_patch_normal_load=z * 5e4,
                patch_stick_area=z * 1e-5,
                patch_slip_area=z * 2e-5,
                patch_contact_area=z * 3e-5,
                patch_frictional_work=z * 0.1,
                wear_mass=np.array([1e-6, 2e-6]),
            ),
            wear_seconds=0.0,
            max_depth_change=float(wear.max()),
        )
        self.passages_done = k
        return r


@pytest.fixture(scope="module")
def installed():
    with pytest.MonkeyPatch.context() as m:
        m.setattr(_core, "Evolution", StandIn)
        yield StandIn


@pytest.fixture
def stand_in(installed):
    StandIn.calls, StandIn.signal_at = [], None
    return StandIn


@pytest.fixture(scope="module")
def ref(installed, scen, tmp_path_factory):
    """An uninterrupted evolution of 4 passages."""
    return run(scen, tmp_path_factory.mktemp("ref"), passages=4)


@pytest.fixture(scope="module")
def scen(tmp_path_factory):
    sc = near_wear_zone(wear={"passages": 3})
    p = tmp_path_factory.mktemp("sc") / "evo.toml"
    p.write_text(sc.to_toml())
    return p


RUN = dict(start=1.25, end=1.5, table=SMALL_TABLE)


def run(scen, out, resume=None, passages=None, **kw):
    return run_command(
        None if scen is None else str(scen),
        out,
        passages,
        resume,
        Console(file=open(os.devnull, "w")),
        **(RUN | kw),
    )


@pytest.mark.slow
def test_an_evolution_is_checkpointed_after_every_passage_and_gathered(stand_in, scen, tmp_path):
    ds = run(scen, tmp_path)
    assert ds.attrs["kind"] == "evolution" and ds.sizes["passage"] == 3
    assert ds.attrs["passages"] == 3 and ds.attrs["passages_done"] == 3
    ck = checkpoint.read(tmp_path)
    assert ck.passages_done == 3 and ck.kind == "evolution"
    assert [f for f, _ in ck.files] == [f"passages/passage-{k:04d}.nc" for k in (1, 2, 3)]
    back = xr.open_dataset(tmp_path / "results.nc", engine="h5netcdf")
    assert back.attrs["interrupted"] == 0 and back["wear_depth"].dims[0] == "passage"
    assert (tmp_path / "report.html").exists() and (tmp_path / "wear_patterns.png").exists()
    p1 = xr.open_dataset(tmp_path / "passages/passage-0001.nc", engine="h5netcdf")
    assert p1.attrs["kind"] == "passage" and p1.attrs["passage"] == 1
    np.testing.assert_array_equal(p1["wear_depth"], back["wear_depth"].sel(passage=1))


@pytest.mark.slow
@pytest.mark.parametrize("at", [(2, 1), (1, 1)])
def test_sigint_inside_a_passage_keeps_the_done_ones_and_resume_gives_the_same(
    stand_in, scen, ref, tmp_path, at
):
    stand_in.signal_at = at
    with pytest.raises(typer.Exit) as e:
        run(scen, tmp_path / "b")
    assert e.value.exit_code == 130
    ck = checkpoint.read(tmp_path / "b")
    assert ck.passages_done == at[0] - 1
    if at[0] > 1:
        part = xr.open_dataset(tmp_path / "b" / "results.nc", engine="h5netcdf")
        assert part.attrs["interrupted"] == 1 and part.sizes["passage"] == at[0] - 1
    else:
        assert not (tmp_path / "b" / "results.nc").exists()
    inflight = xr.open_dataset(tmp_path / "b" / f"passages/passage-{at[0]:04d}.nc")
    assert inflight.attrs["interrupted"] == 1
    # A new run into the directory of an unfinished evolution is refused.
    if at[0] > 1:
        with pytest.raises(RailcorrError, match="holds an unfinished run"):
            run(scen, tmp_path / "b")
    stand_in.signal_at = None
    ds = run(None, None, resume=tmp_path / "b", start=None, end=None, table=None)
    assert ds.sizes["passage"] == 3
    for v in ref.data_vars:
        want = ref[v].sel(passage=[1, 2, 3]) if "passage" in ref[v].dims else ref[v]
        assert np.asarray(ds[v]).tobytes() == np.asarray(want).tobytes(), v
    # and once more: complete, nothing to run
    n = len(stand_in.calls)
    run(None, None, resume=tmp_path / "b", start=None, end=None, table=None)
    assert len(stand_in.calls) == n


@pytest.mark.slow
def test_a_finished_evolution_is_continued_for_more_passages(stand_in, scen, ref, tmp_path):
    run(scen, tmp_path / "b")
    ds = run(None, None, resume=tmp_path / "b", passages=4, start=None, end=None, table=None)
    assert ds.sizes["passage"] == 4
    for v in ("wear_depth", "normal_load", "rail_profile_change"):
        assert np.asarray(ds[v]).tobytes() == np.asarray(ref[v]).tobytes(), v
    with pytest.raises(RailcorrError, match="4 passages done already"):
        run(None, None, resume=tmp_path / "b", passages=2, start=None, end=None, table=None)


def test_the_evolution_sweep_kind_runs_and_reduces_a_point(stand_in, tmp_path):
    import importlib

    sweep = importlib.import_module("railcorr.sweep")

    sw = sweep.load_sweep(
        {
            "scenario": "jin2006",
            "kind": "evolution",
            "options": {"passages": 2, "start": 1.25, "end": 1.5, "table": list(SMALL_TABLE)},
            "grid": {"operation.speed": [22.0]},
        }
    )
    assert sw.kind.name == "evolution" and sw.options["passages"] == 2
    sc = near_wear_zone()
    ds = sweep._evolution_run(sc, sw.options)
    assert ds.attrs["kind"] == "evolution" and ds.sizes["passage"] == 2
    red = sweep._evolution_reduce(ds)
    # the stand-in's wear: 1e-7 0.9^k (1 + 0.3 cos(2 pi (x - 1e-4 k) / 0.03)) at y = 0
    np.testing.assert_allclose(red["undulatory_wear_first"], 2 * 0.3e-7 * 0.9, rtol=1e-2)
    np.testing.assert_allclose(red["undulatory_wear_last"], 2 * 0.3e-7 * 0.81, rtol=1e-2)
    np.testing.assert_allclose(red["wave_shift_last"], 1e-4, rtol=1e-2)
    np.testing.assert_allclose(red["wear_mass_total"], [2e-6, 4e-6])
    with pytest.raises(RailcorrError, match="passages"):
        sweep.load_sweep(
            {
                "scenario": "jin2006",
                "kind": "evolution",
                "options": {"passages": 0},
                "grid": {"operation.speed": [22.0]},
            }
        )


def test_the_stand_in_takes_only_what_the_engine_takes():
    # stand_in_for binds every call to _core.Evolution's own signatures
    e = StandIn("{}", start=1.0)
    with pytest.raises(TypeError):
        e.run_passage(progress=None, progress_every=2000)
    with pytest.raises(TypeError):
        StandIn("{}", passages=3)
    with pytest.raises(AssertionError, match="lacks"):

        @stand_in_for(_core.Evolution)
        class Partial:
            def run_passage(self, progress=None):
                return {}
