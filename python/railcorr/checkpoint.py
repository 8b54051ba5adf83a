"""Checkpoints of ``railcorr run`` and of ``railcorr.evolve(..., checkpoint_dir=DIR)``: what a
killed run needs to continue where it stopped and give the numbers an uninterrupted run gives.

A run directory holds ``checkpoint.bin`` next to its results. It is rewritten after every
passage (and once before the first), always through a temporary file that is flushed, fsynced
and renamed into place (``os.replace``), so a kill at any moment — ``kill -9`` included — leaves
either the previous checkpoint or the new one, never a torn file. It holds:

- the scenario (JSON) and its fingerprint (SHA-256 of the canonical JSON), the program version
  and the run's options (start, end, contact table): a resume of another scenario or program
  version is refused in one line;
- the passages done and the passages asked for;
- the engine's own state between passages (``_core.Evolution.checkpoint()`` bytes; empty for a
  single passage, which restarts from its beginning);
- the per-passage results files written so far, each with its SHA-256 (they live in
  ``passages/``; a missing or altered one is named on resume).

File layout: ``MAGIC``, an 8-byte little-endian header length, the header (UTF-8 JSON), the
engine bytes, and the SHA-256 of everything before it (32 bytes): a truncated or altered file is
recognised as corrupt.
"""

from __future__ import annotations

import hashlib
import json
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

from railcorr import _core
from railcorr.errors import RailcorrError

MAGIC = b"railcorr checkpoint\n"
FORMAT = 1
"""Version of this file layout (the header says it; another is refused)."""
NAME = "checkpoint.bin"
"""The checkpoint's file name in a run directory."""


def _as_option(key: str, value) -> str:
    """A run option as the command line has it: "--start 98.7 m", "--no-wear", "with wear",
    "without --end"."""
    if key == "wear":
        return "with wear" if value else "--no-wear"
    if value is None:
        return f"without --{key.replace('_', '-')}"
    if isinstance(value, float):
        return f"--{key.replace('_', '-')} {value:g}" + (" m" if key in ("start", "end") else "")
    if isinstance(value, list | tuple):
        return f"--{key.replace('_', '-')} " + ",".join(f"{x:g}" for x in value)
    return f"--{key.replace('_', '-')} {value}"


def fingerprint(scenario_json: str) -> str:
    """SHA-256 (hex) of the scenario's canonical JSON (keys sorted) without ``wear.passages``
    (how many passages to run is the checkpoint's own count: a finished run can be continued
    for more): equal scenarios, equal fingerprints, however the file spelled them."""
    data = json.loads(scenario_json)
    data.get("wear", {}).pop("passages", None)
    canon = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canon.encode("utf-8")).hexdigest()


def file_sha256(path: Path) -> str:
    """SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write(path: Path, data: bytes) -> Path:
    """Writes `data` to `path` so that a crash leaves the old file or the new one: a temporary
    file in the same directory, flushed and fsynced, renamed into place, the directory fsynced."""
    path = Path(path)
    part = path.with_name(path.name + ".part")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(part, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(part, path)
        _fsync_dir(path.parent)
    except OSError as e:
        part.unlink(missing_ok=True)
        raise RailcorrError(f"cannot write {path}: {e}") from None
    return path


@dataclass
class Checkpoint:
    """The state of a run between passages (see the module's docstring)."""

    scenario_json: str
    passages: int
    """Passages asked for."""
    passages_done: int = 0
    options: dict = field(default_factory=dict)
    """The run's options that change its numbers: start, end (m), table."""
    engine: bytes = b""
    """The engine's state after `passages_done` passages (empty for a single passage)."""
    files: list[tuple[str, str]] = field(default_factory=list)
    """Per-passage results files written so far: (path relative to the run directory, SHA-256)."""
    version: str = _core.__version__
    kind: str = "passage"
    name: str = ""
    """The scenario's name and the preset it starts from (for the report)."""
    preset: str = ""
    """What the run writes: ``passage`` (one passage) or ``evolution``."""

    @property
    def scenario_fingerprint(self) -> str:
        return fingerprint(self.scenario_json)

    def to_bytes(self) -> bytes:
        header = {
            "format": FORMAT,
            "railcorr_version": self.version,
            "kind": self.kind,
            "scenario": self.scenario_json,
            "scenario_name": self.name,
            "scenario_preset": self.preset,
            "scenario_fingerprint": self.scenario_fingerprint,
            "passages": self.passages,
            "passages_done": self.passages_done,
            "options": self.options,
            "files": [list(f) for f in self.files],
            "engine_bytes": len(self.engine),
            "engine_sha256": hashlib.sha256(self.engine).hexdigest(),
        }
        h = json.dumps(header, sort_keys=True).encode("utf-8")
        body = MAGIC + struct.pack("<Q", len(h)) + h + self.engine
        return body + hashlib.sha256(body).digest()

    @classmethod
    def from_bytes(cls, data: bytes, where: str = "checkpoint") -> Checkpoint:
        """Parses a checkpoint; one-line RailcorrError naming what is wrong if it is corrupt."""

        def corrupt(why: str) -> RailcorrError:
            return RailcorrError(f"{where}: corrupt checkpoint ({why}); nothing was changed")

        if not data.startswith(MAGIC):
            raise corrupt("it does not start as a railcorr checkpoint")
        if len(data) < len(MAGIC) + 8 + 32:
            raise corrupt(f"truncated, {len(data)} bytes")
        body, digest = data[:-32], data[-32:]
        if hashlib.sha256(body).digest() != digest:
            raise corrupt("its checksum does not match: truncated or altered")
        (n,) = struct.unpack("<Q", body[len(MAGIC) : len(MAGIC) + 8])
        start = len(MAGIC) + 8
        try:
            header = json.loads(body[start : start + n].decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise corrupt(f"unreadable header: {e}") from None
        engine = body[start + n :]
        if header.get("format") != FORMAT:
            raise RailcorrError(
                f"{where}: checkpoint format {header.get('format')!r}, this railcorr reads "
                f"format {FORMAT}; nothing was changed"
            )
        if len(engine) != header["engine_bytes"]:
            raise corrupt(f"{len(engine)} engine bytes, the header says {header['engine_bytes']}")
        return cls(
            scenario_json=header["scenario"],
            passages=int(header["passages"]),
            passages_done=int(header["passages_done"]),
            options=dict(header["options"]),
            engine=bytes(engine),
            files=[(str(a), str(b)) for a, b in header["files"]],
            version=str(header["railcorr_version"]),
            kind=str(header["kind"]),
            name=str(header.get("scenario_name", "")),
            preset=str(header.get("scenario_preset", "")),
        )


def path_in(run_dir: Path) -> Path:
    return Path(run_dir) / NAME


def write(run_dir: Path, ck: Checkpoint) -> Path:
    """Writes the checkpoint of a run directory atomically."""
    return atomic_write(path_in(run_dir), ck.to_bytes())


def read(run_dir: Path) -> Checkpoint | None:
    """The checkpoint of a run directory, None if it has none; one-line RailcorrError if it is
    corrupt."""
    p = path_in(run_dir)
    if not p.exists():
        return None
    try:
        data = p.read_bytes()
    except OSError as e:
        raise RailcorrError(f"{p}: cannot read the checkpoint: {e}") from None
    return Checkpoint.from_bytes(data, where=str(p))


def check_resumable(ck: Checkpoint, run_dir: Path, scenario_json: str | None, options: dict):
    """Refuses, in one line naming what differs, to continue a checkpoint with another scenario,
    program version or options, or one whose per-passage files are missing or altered.
    `scenario_json` None: the user gave none (the checkpoint's is used)."""
    where = path_in(run_dir)
    if ck.version != _core.__version__:
        raise RailcorrError(
            f"{where}: written by railcorr {ck.version}, this is railcorr {_core.__version__}: "
            "a run is continued by the program version that started it (the numbers would "
            "differ); nothing was changed"
        )
    if scenario_json is not None and fingerprint(scenario_json) != ck.scenario_fingerprint:
        ours = json.loads(scenario_json)
        theirs = json.loads(ck.scenario_json)
        for d in (ours, theirs):
            d.get("wear", {}).pop("passages", None)
        keys = _differing_keys(ours, theirs)
        what = ", ".join(keys[:5]) + (" ..." if len(keys) > 5 else "") if keys else "its content"
        raise RailcorrError(
            f"{where}: the run there is of another scenario "
            f'("{ck.name or "?"}"; differs in {what}); resume it without a scenario '
            "argument, or run this scenario into another directory; nothing was changed"
        )
    for k, v in options.items():
        if v is not None and ck.options.get(k) != v:
            raise RailcorrError(
                f"{where}: the run there was made {_as_option(k, ck.options.get(k))}, not "
                f"{_as_option(k, v)}; resume it without that option; nothing was changed"
            )
    # The run cannot continue past a passage whose file is gone or altered: say how to go on
    # (the file back, or the run started again, which a new run does once the checkpoint is
    # gone, replacing the files railcorr wrote there).
    again = (
        f"restore it, or start the run again: remove {where} and run again into "
        f"{run_dir} (its files are then replaced), or run into another directory; nothing "
        "was changed"
    )
    for rel, sha in ck.files:
        p = Path(run_dir) / rel
        if not p.exists():
            raise RailcorrError(f"{p}: missing, the checkpoint counts it as done; {again}")
        if file_sha256(p) != sha:
            raise RailcorrError(
                f"{p}: altered since the checkpoint was written (SHA-256 differs); {again}"
            )


def _differing_keys(a: dict, b: dict, prefix: str = "") -> list[str]:
    out = []
    for k in sorted(set(a) | set(b)):
        x, y = a.get(k), b.get(k)
        key = f"{prefix}{k}"
        if isinstance(x, dict) and isinstance(y, dict):
            out.extend(_differing_keys(x, y, key + "."))
        elif x != y:
            out.append(key)
    return out


__all__ = [
    "NAME",
    "Checkpoint",
    "atomic_write",
    "check_resumable",
    "file_sha256",
    "fingerprint",
    "read",
    "write",
]
