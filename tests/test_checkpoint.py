"""Checkpoints (railcorr.checkpoint): written atomically, read back exactly, and every way a
checkpoint can be wrong is refused in one line naming what is wrong, with nothing changed."""

import os
from pathlib import Path

import pytest
import railcorr
from conftest import stand_in_for
from railcorr import checkpoint
from railcorr.checkpoint import Checkpoint
from railcorr.errors import RailcorrError


def _ck(**kw):
    sc = railcorr.load_scenario("jin2006-evolution")
    base = dict(
        scenario_json=sc.to_json(),
        passages=3,
        passages_done=1,
        options={"start": None, "end": 12.5, "table": None},
        engine=bytes(range(256)) * 5,
        files=[("passages/passage-0001.nc", "ab" * 32)],
        kind="evolution",
        name="jin2006-evolution",
        preset="jin2006-evolution",
    )
    base.update(kw)
    return Checkpoint(**base)


def test_a_checkpoint_reads_back_as_written(tmp_path):
    ck = _ck()
    checkpoint.write(tmp_path, ck)
    back = checkpoint.read(tmp_path)
    assert back == ck
    assert not list(tmp_path.glob("*.part"))
    assert checkpoint.read(tmp_path / "nothing-here") is None


@pytest.mark.parametrize(
    "damage, why",
    [
        (lambda b: b[: len(b) // 2], "checksum"),
        (lambda b: b[:-1] + bytes([b[-1] ^ 1]), "checksum"),
        (lambda b: b[:100] + bytes([b[100] ^ 0x40]) + b[101:], "checksum"),
        (lambda b: b"", "does not start as a railcorr checkpoint"),
        (lambda b: b"PK\x03\x04" + b[4:], "does not start as a railcorr checkpoint"),
        (lambda b: b[:30], "truncated"),
    ],
)
def test_a_corrupt_checkpoint_is_named_in_one_line(tmp_path, damage, why):
    checkpoint.write(tmp_path, _ck())
    p = checkpoint.path_in(tmp_path)
    bad = damage(p.read_bytes())
    p.write_bytes(bad)
    with pytest.raises(RailcorrError) as e:
        checkpoint.read(tmp_path)
    msg = str(e.value)
    assert "corrupt checkpoint" in msg and why in msg and "\n" not in msg
    assert str(p) in msg
    assert p.read_bytes() == bad  # nothing was changed


def test_fingerprint_ignores_spelling_and_the_passage_count():
    sc = railcorr.load_scenario("jin2006-evolution")
    a = checkpoint.fingerprint(sc.to_json())
    import json

    d = json.loads(sc.to_json())
    respelled = json.dumps(dict(reversed(list(d.items()))), indent=3)
    assert checkpoint.fingerprint(respelled) == a
    assert checkpoint.fingerprint(sc.replace(wear={"passages": 40}).to_json()) == a
    assert checkpoint.fingerprint(sc.replace(operation={"speed": 20.0}).to_json()) != a


def test_resume_is_refused_for_another_scenario_version_option_or_altered_files(tmp_path):
    f = tmp_path / "passages" / "passage-0001.nc"
    f.parent.mkdir()
    f.write_bytes(b"passage one")
    ck = _ck(files=[("passages/passage-0001.nc", checkpoint.file_sha256(f))])
    sc = railcorr.load_scenario("jin2006-evolution")
    checkpoint.check_resumable(ck, tmp_path, sc.to_json(), {"end": 12.5})  # same: fine
    checkpoint.check_resumable(ck, tmp_path, None, {"end": None})  # nothing given: fine

    def refused(*args):
        with pytest.raises(RailcorrError) as e:
            checkpoint.check_resumable(*args)
        assert "\n" not in str(e.value) and "nothing was changed" in str(e.value)
        return str(e.value)

    other = sc.replace(operation={"speed": 20.0}, corrugation={"depth": 1e-5})
    msg = refused(ck, tmp_path, other.to_json(), {})
    assert "another scenario" in msg and "corrugation.depth, operation.speed" in msg
    assert "railcorr" in refused(_ck(version="0.0.1", files=ck.files), tmp_path, None, {})
    assert "was made --end 12.5 m, not --end 20 m" in refused(ck, tmp_path, None, {"end": 20.0})
    f.write_bytes(b"passage one, altered")
    assert "altered" in refused(ck, tmp_path, None, {})
    f.unlink()
    assert "missing" in refused(ck, tmp_path, None, {})


def test_atomic_write_leaves_the_old_file_when_the_write_fails(tmp_path, monkeypatch):
    p = tmp_path / "x.bin"
    checkpoint.atomic_write(p, b"old")

    @stand_in_for(os.replace)
    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(RailcorrError, match="disk full"):
        checkpoint.atomic_write(p, b"new")
    assert p.read_bytes() == b"old"
    assert not Path(str(p) + ".part").exists()
