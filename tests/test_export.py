"""``railcorr export``: every time history of a results file as a CSV table that reads back to
the same doubles, with its columns named by the coordinates and units."""

import subprocess
import sys

import numpy as np
import pytest
from railcorr.errors import RailcorrError
from railcorr.export import time_histories, to_csv


@pytest.fixture(scope="module")
def passage(tmp_path_factory):
    from conftest import SMALL_TABLE, near_wear_zone
    from railcorr import run
    from railcorr.results import write_netcdf

    ds = run(near_wear_zone(), start=1.25, end=1.3, table=SMALL_TABLE, wear=False)
    path = tmp_path_factory.mktemp("export") / "results.nc"
    write_netcdf(ds, path)
    return ds, path


def test_every_time_history_reads_back_bitwise(passage, tmp_path):
    ds, _ = passage
    paths = to_csv(ds, tmp_path)
    assert [p.stem for p in paths] == time_histories(ds)
    for p in paths:
        da = ds[p.stem]
        header = p.read_text().splitlines()[0].split(",")
        table = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
        assert header[:2] == ["time [s]", "distance [m]"]
        np.testing.assert_array_equal(table[:, 0], ds["time"].values)
        others = [d for d in da.dims if d != "time"]
        want = da.transpose("time", *others).values.reshape(da.sizes["time"], -1)
        np.testing.assert_array_equal(table[:, 2:], want)
        assert len(header) == 2 + want.shape[1]
        assert all(h.endswith(f"[{da.attrs['units']}]") for h in header[2:]), header
    pn = (tmp_path / "patch_normal_load.csv").read_text().splitlines()[0]
    assert "patch_normal_load_wheel1_tread [N]" in pn and "wheel4_flange" in pn


def test_an_unknown_variable_is_one_line(passage, tmp_path):
    ds, _ = passage
    with pytest.raises(RailcorrError, match="--variables bogus: not a time history"):
        to_csv(ds, tmp_path, ["normal_load", "bogus"])


def test_the_command_writes_beside_the_file_by_default(passage):
    _, path = passage
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "railcorr.cli",
            "export",
            str(path),
            "--variables",
            "normal_load,derailment_quotient",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "2 time histories" in r.stdout
    assert sorted(p.name for p in (path.parent / "csv").iterdir()) == [
        "derailment_quotient.csv",
        "normal_load.csv",
    ]
