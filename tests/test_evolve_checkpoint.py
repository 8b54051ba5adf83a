"""`railcorr.evolve(..., checkpoint_dir=DIR)`: a library user's evolution kept in a run directory
(checkpoint after every passage, each passage's file) and continued from it, with the numbers
of an uninterrupted run."""

import numpy as np
import pytest
import railcorr
from conftest import SMALL_TABLE, near_wear_zone
from railcorr import checkpoint
from railcorr.errors import RailcorrError

pytestmark = pytest.mark.slow

RUN = {"start": 1.25, "end": 4.0, "table": SMALL_TABLE}
"""Both wheelsets cross the whole 0.1 m wear zone at 2.55-2.65 m (as tests/bitwise_cases.py)."""


def scenario():
    return near_wear_zone(wear={"zone_length": 0.1})


def test_evolve_two_passages_then_resume_to_three_is_bitwise_three_in_one_go(tmp_path):
    sc = scenario()
    two = railcorr.evolve(sc, 2, checkpoint_dir=tmp_path / "run", **RUN)
    ck = checkpoint.read(tmp_path / "run")
    assert two.sizes["passage"] == 2 and ck.passages_done == 2 and ck.kind == "evolution"
    assert [f for f, _ in ck.files] == [f"passages/passage-{k:04d}.nc" for k in (1, 2)]
    calls = []
    three = railcorr.evolve(
        sc, 3, checkpoint_dir=tmp_path / "run", progress=lambda k, f, s: calls.append(k), **RUN
    )
    assert set(calls) == {3}  # passages 1 and 2 were not run again
    assert three.attrs["passages_done"] == 3 and three.attrs["interrupted"] == 0
    once = railcorr.evolve(sc, 3, **RUN)
    assert sorted(three.data_vars) == sorted(once.data_vars)
    for v in once.variables:
        a, b = np.asarray(three[v]), np.asarray(once[v])
        assert a.dtype == b.dtype and a.shape == b.shape, v
        assert a.tobytes() == b.tobytes(), v
    # another scenario into the directory of a finished run: a new run (as `railcorr run`),
    # but an unfinished one is never written over
    ck = checkpoint.read(tmp_path / "run")
    ck.passages = 5
    checkpoint.write(tmp_path / "run", ck)
    other = sc.replace(wear={"zone_length": 0.11})
    with pytest.raises(RailcorrError, match="holds an unfinished run of another scenario"):
        railcorr.evolve(other, 1, checkpoint_dir=tmp_path / "run", **RUN)
