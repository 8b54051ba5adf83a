"""Sweeps: many scenarios, one command, on Dask (a local cluster on the machine's cores by
default, or any running Dask scheduler).

A sweep file (TOML)::

    scenario = "jin2006"        # preset name or scenario file (relative to the sweep file)
    kind = "passage"            # what runs at each point: "receptance", "passage", "evolution",
                                # "growth"
    [options]                   # options of the kind (passage: start, end, table, shift_lead;
                                # evolution: passages, start, end, table; growth: seeds,
                                # passages, bands, method, start, end)
    start = 88.0                # m, bogie distance where each passage starts
    end = 94.0                  # m, and where it stops
    [grid]                      # every combination of these (each key a dimension)
    "operation.speed" = [16.67, 22.22]                              # m/s
    "pad.stiffness_vertical" = {start = 5.0e7, stop = 1.2e8, num = 4}  # N/m, a range
    [zip]                       # lists of one length, varied together (one dimension, "case")
    "corrugation.wavelength" = [0.03, 0.06]                          # m
    "corrugation.depth" = [1.0e-5, 2.0e-5]                           # m

A range is ``{start, stop, num}`` (num values from start to stop) or ``{start, stop, step}``
(from start by step up to stop, stop included when it falls on a step). The whole sweep is
checked before anything runs — every point's scenario, the kind's options — and a bad file is
refused with one line.

Each point runs on a Dask worker; when it finishes, its files are written to
``DIR/points/NNNN-HASH/``: the kind's results file and ``point.nc`` (its per-point quantities),
or ``error.txt`` if it failed (the others go on). The hash is that of the kind, its options and
the point's scenario: a re-run skips the points whose ``point.nc`` exists (a killed sweep loses
only the points in flight) and runs the failed ones again. ``DIR/sweep.nc`` gathers the
per-point quantities with the swept keys as dimensions.

A kind is two functions, registered with ``register``: one runs a point (scenario, options) ->
Dataset, the other reduces that Dataset to the quantities that matter per point.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import time
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from railcorr.errors import RailcorrError, ScenarioError
from railcorr.results import open_results, stamp, write_netcdf
from railcorr.scenario import Scenario, load_scenario

# ---------------------------------------------------------------- kinds


@dataclass(frozen=True)
class Option:
    """An option of a sweep kind: its type, unit, default and a check of its value (returns an
    error text, or None if the value is good)."""

    kind: type
    unit: str
    default: Any
    doc: str
    check: Callable[[Any], str | None] = lambda v: None


@dataclass(frozen=True)
class Kind:
    """What runs at each point of a sweep.

    ``run(scenario, options) -> Dataset``: the point's full results (written as ``file``);
    ``reduce(Dataset) -> Dataset``: the quantities that matter per point (scalars or small
    arrays with their own dimensions; the same variables at every point), gathered into
    sweep.nc. Both must be module-level functions (they travel to the Dask workers)."""

    name: str
    run: Callable[[Scenario, dict[str, Any]], xr.Dataset]
    reduce: Callable[[xr.Dataset], xr.Dataset]
    file: str
    options: dict[str, Option] = field(default_factory=dict)
    # True if one point already uses every core (the receptance: rayon over frequencies): the
    # local cluster then defaults to one worker, as more only compete for the same cores.
    parallel_inside: bool = False


KINDS: dict[str, Kind] = {}


def register(kind: Kind) -> Kind:
    """Makes a kind available to sweep files (``kind = "NAME"``)."""
    KINDS[kind.name] = kind
    return kind


def _receptance_run(sc: Scenario, options: dict[str, Any]) -> xr.Dataset:
    from railcorr.receptance import receptance

    return receptance(sc)


def _receptance_reduce(ds: xr.Dataset) -> xr.Dataset:
    # The curves, the three pinned-pinned frequencies and the lowest natural frequency; the
    # load positions depend on the sleeper spacing, so only their labels are kept.
    out = ds[["receptance_magnitude", "receptance_phase"]].drop_vars("position_x").copy()
    for k in ("vertical", "lateral", "torsion"):
        out[f"pinned_pinned_{k}"] = (
            (),
            float(ds.attrs[f"pinned_pinned_{k}_hz"]),
            {"units": "Hz", "long_name": f"{k} pinned-pinned frequency"},
        )
    out["first_natural_frequency"] = (
        (),
        float(ds["natural_frequency"].values[0]),
        {"units": "Hz", "long_name": "lowest natural frequency of the track"},
    )
    return out


def _passage_run(sc: Scenario, options: dict[str, Any]) -> xr.Dataset:
    from railcorr.passage import run

    kw = {k: options[k] for k in ("start", "end", "shift_lead") if options.get(k) is not None}
    if options.get("table") is not None:
        kw["table"] = tuple(options["table"])
    # The dynamics only: the reduction reads none of the wear (the evolution kind sweeps it).
    return run(sc, wear=False, **kw)


def _passage_reduce(ds: xr.Dataset) -> xr.Dataset:
    from railcorr import paper
    from railcorr.passage import (
        G,
        _harmonic_ptp,
        acceleration_table,
        creep_saturation,
        passing_frequency,
        steady_curving,
        wear_zone_mask,
    )

    wheels = [1, 2, 3, 4]
    zone = {ws: np.asarray(wear_zone_mask(ds, ws)) for ws in (1, 2)}
    f0 = passing_frequency(ds)
    fluct, harm = [], []
    for w in wheels:
        m = zone[1 if w <= 2 else 2]
        n = np.asarray(ds["normal_load"].sel(wheel=w))[m]
        fluct.append(float(n.max() - n.min()) if n.size else math.nan)
        if f0 is not None and n.size:
            # _harmonic_ptp gives g: back to N.
            harm.append(_harmonic_ptp(n, np.asarray(ds["time"])[m], f0) * G)
        else:
            harm.append(math.nan)
    tab = acceleration_table(ds) if zone[1].any() else {"vertical": [math.nan] * 9}
    lat = tab.get("lateral", [math.nan] * 7) + [math.nan, math.nan]
    st = steady_curving(ds)
    return xr.Dataset(
        {
            "normal_load_fluctuation": (
                "wheel",
                fluct,
                {"units": "N", "long_name": "normal load max - min in the wear zone"},
            ),
            "normal_load_at_passing_frequency": (
                "wheel",
                harm,
                {
                    "units": "N",
                    "long_name": "peak-to-trough of the normal load's harmonic at the passing "
                    "frequency v / lambda in the wear zone",
                },
            ),
            "table3_acceleration": (
                ("direction", "location"),
                np.array([tab["vertical"], lat]) * G,
                {
                    "units": "m/s^2",
                    "long_name": "peak-to-trough acceleration in the wear zone, as the paper's "
                    "Table 3 (divide by 9.81 m/s^2 for its g)",
                },
            ),
            "lateral_shift": (
                "wheelset",
                np.array(st["lateral_shift_mm"]) * 1e-3,
                {"units": "m", "long_name": "mean lateral shift over the last 20 m in the circle"},
            ),
            "yaw": (
                "wheelset",
                np.radians(st["yaw_deg"]),
                {"units": "rad", "long_name": "mean yaw over the last 20 m in the circle"},
            ),
            "creep_saturation": (
                "wheel",
                creep_saturation(ds),
                {"units": "-", "long_name": "|F_t| / (f N) over the last 20 m in the circle"},
            ),
        },
        coords={
            "wheel": wheels,
            "wheelset": [1, 2],
            "direction": ["vertical", "lateral"],
            "location": list(paper.TABLE3_COLUMNS),
        },
    )


def _positive_distance(v) -> str | None:
    return None if v is None or (math.isfinite(v) and v >= 0) else "must be >= 0 m"


def _table(v) -> str | None:
    if v is None:
        return None
    if len(v) != 4 or not all(isinstance(x, int | float) for x in v):
        return "must be [half range of lateral shift m, points, half range of yaw rad, points]"
    if not (v[0] > 0 and v[2] > 0 and int(v[1]) >= 3 and int(v[3]) >= 3):
        return "ranges must be > 0 and the point counts >= 3"
    return None


register(
    Kind("receptance", _receptance_run, _receptance_reduce, "receptance.nc", parallel_inside=True)
)
register(
    Kind(
        "passage",
        _passage_run,
        _passage_reduce,
        "results.nc",
        options={
            "start": Option(
                float, "m", None, "bogie distance where each passage starts", _positive_distance
            ),
            "end": Option(
                float, "m", None, "bogie distance where each passage stops", _positive_distance
            ),
            "shift_lead": Option(float, "spans", None, "window moved this many spans past"),
            "table": Option(list, "-", None, "contact-geometry table (y m, n, yaw rad, n)", _table),
        },
    )
)


def _evolution_run(sc: Scenario, options: dict[str, Any]) -> xr.Dataset:
    from railcorr.evolution import evolve

    kw = {k: options[k] for k in ("start", "end") if options.get(k) is not None}
    if options.get("table") is not None:
        kw["table"] = tuple(options["table"])
    return evolve(sc, passages=options.get("passages"), **kw)


def _evolution_reduce(ds: xr.Dataset) -> xr.Dataset:
    from railcorr.evolution import wave_depth, wave_shift, worn_part
    from railcorr.summary import _load_amplitude

    wd = worn_part(ds)["wear_depth"]
    depth = wave_depth(wd)
    last = ds["passage"].values[-1]
    first = ds["passage"].values[0]
    shift = wave_shift(ds).sel(passage=last).values if ds.sizes["passage"] > 1 else np.zeros(4)
    amp = _load_amplitude(ds) or ([math.nan] * 4, [math.nan] * 4)
    per_wheel = {
        "undulatory_wear_first": (
            depth.sel(passage=first).values,
            "m",
            "peak to trough of the maximum undulatory wear depth of the first passage",
        ),
        "undulatory_wear_last": (
            depth.sel(passage=last).values,
            "m",
            "peak to trough of the maximum undulatory wear depth of the last passage",
        ),
        "constant_wear_last": (
            wd.sel(passage=last).max("y").mean("x").values,
            "m",
            "constant wear of the last passage (deepest across the head, mean along the zone)",
        ),
        "wave_shift_last": (
            shift,
            "m",
            "shift of the undulatory wave from the first to the last passage (+ forward)",
        ),
        "load_amplitude_first": (
            np.asarray(amp[0]),
            "N",
            "peak to trough of the normal load in the wear zone, first passage",
        ),
        "load_amplitude_last": (
            np.asarray(amp[1]),
            "N",
            "peak to trough of the normal load in the wear zone, last passage",
        ),
    }
    out = xr.Dataset(
        {
            k: ("wheel", np.asarray(v, dtype=float), {"units": u, "long_name": d})
            for k, (v, u, d) in per_wheel.items()
        },
        coords={"wheel": [1, 2, 3, 4], "rail": [1, 2]},
    )
    out["wear_mass_total"] = (
        "rail",
        ds["wear_mass"].sum("passage").values,
        {"units": "kg", "long_name": "material removed from each rail over the passages"},
    )
    return out


def _passages(v) -> str | None:
    return None if v is None or v >= 1 else "must be at least 1"


register(
    Kind(
        "evolution",
        _evolution_run,
        _evolution_reduce,
        "results.nc",
        options={
            "passages": Option(
                int, "-", None, "passages at each point (default wear.passages)", _passages
            ),
            "start": Option(
                float, "m", None, "bogie distance where each passage starts", _positive_distance
            ),
            "end": Option(
                float, "m", None, "bogie distance where each passage stops", _positive_distance
            ),
            "table": Option(list, "-", None, "contact-geometry table (y m, n, yaw rad, n)", _table),
        },
    )
)


def _growth_run(sc: Scenario, options: dict[str, Any]) -> xr.Dataset:
    from railcorr.growth import growth

    kw = {k: options[k] for k in ("start", "end") if options.get(k) is not None}
    if options.get("seeds") is not None:
        kw["seeds"] = [int(s) for s in options["seeds"]]
    if options.get("bands") is not None:
        kw["bands"] = (float(options["bands"][0]), float(options["bands"][1]))
    if options.get("method") is not None:
        kw["method"] = str(options["method"])
    if options.get("table") is not None:
        kw["table"] = tuple(options["table"])
    # a point's runs one after another: the sweep runs its points side by side
    return growth(sc, passages=options.get("passages") or 1, workers=1, **kw)


def _growth_reduce(ds: xr.Dataset) -> xr.Dataset:
    # Per point: the growth rate per band (first passage) per wheel and rail, mean and spread
    # over the seeds, the pooled phase; bands not resolvable are NaN.
    p = ds["passage"].values[0]
    keep = [
        "growth_mean",
        "growth_std",
        "growth_pooled",
        "phase_pooled",
        "growth_rail_mean",
        "growth_rail_std",
        "growth_rail_pooled",
        "phase_rail_pooled",
    ]
    out = ds[keep].sel(passage=p, drop=True)
    out["resolvable"] = ds["resolvable"]
    return out.drop_vars([c for c in out.coords if c not in ("band", "wheel", "rail")])


def _seeds(v) -> str | None:
    if v is None:
        return None
    ok = v and all(isinstance(x, int) and x >= 0 for x in v) and len(set(v)) == len(v)
    return None if ok else "must be a list of distinct integers >= 0"


def _growth_method(v) -> str | None:
    from railcorr.growth import METHODS

    return None if v is None or v in METHODS else f"must be one of {', '.join(METHODS)}"


def _bands(v) -> str | None:
    if v is None:
        return None
    ok = len(v) == 2 and all(isinstance(x, int | float) for x in v) and 0 < v[0] < v[1]
    return None if ok else "must be [lowest, highest] band centre in m, 0 < lowest < highest"


register(
    Kind(
        "growth",
        _growth_run,
        _growth_reduce,
        "growth.nc",
        options={
            "seeds": Option(list, "-", None, "roughness.seed of each run", _seeds),
            "passages": Option(int, "-", None, "passages of each run (default 1)", _passages),
            "bands": Option(list, "m", None, "[lowest, highest] band centre", _bands),
            "method": Option(
                str, "-", None, "antisymmetric (default), reference or none", _growth_method
            ),
            "start": Option(
                float, "m", None, "bogie distance where each passage starts", _positive_distance
            ),
            "end": Option(
                float, "m", None, "bogie distance where each passage stops", _positive_distance
            ),
            "table": Option(list, "-", None, "contact-geometry table (y m, n, yaw rad, n)", _table),
        },
    )
)

# ---------------------------------------------------------------- the sweep file


@dataclass
class Point:
    """One point of a sweep: its index along each dimension, the changed keys, its scenario."""

    index: tuple[int, ...]
    changes: dict[str, Any]
    scenario: Scenario
    id: str = ""


@dataclass
class Sweep:
    """A checked sweep: base scenario, kind, options, dimensions (name, {key: values}), points."""

    base: Scenario
    kind: Kind
    options: dict[str, Any]
    dims: list[tuple[str, dict[str, list]]]
    points: list[Point]
    text: str = ""

    @property
    def keys(self) -> list[str]:
        return [k for _, keys in self.dims for k in keys]


def dim_name(key: str) -> str:
    """NetCDF names cannot hold dots: "pad.stiffness_vertical" -> "pad__stiffness_vertical"."""
    return key.replace(".", "__")


def _toml(v) -> str:
    """A value as it is written in the sweep file (TOML), for messages: strings in double
    quotes, true/false, [lists] and {tables}, not Python's spelling of them."""
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml(x)}" for k, x in v.items()) + "}"
    return str(v)


_TYPE_NAMES = {
    float: "a number",
    int: "an integer",
    bool: "true or false",
    str: "a string",
    list: "a list",
}


def _values(where: str, key: str, v) -> list:
    if isinstance(v, dict):
        extra = set(v) - {"start", "stop", "num", "step"}
        if extra or "start" not in v or "stop" not in v or ("num" in v) == ("step" in v):
            raise RailcorrError(
                f'{where} "{key}" = {_toml(v)}: a range is {{start, stop, num}} or '
                "{start, stop, step}"
            )
        a, b = v["start"], v["stop"]
        if not all(isinstance(x, int | float) and math.isfinite(x) for x in (a, b)):
            raise RailcorrError(f'{where} "{key}": start and stop must be numbers')
        if "num" in v:
            n = v["num"]
            if not isinstance(n, int) or n < 1:
                raise RailcorrError(f'{where} "{key}": num = {_toml(n)}: must be an integer >= 1')
            return [float(x) for x in np.linspace(a, b, n)]
        step = v["step"]
        if not isinstance(step, int | float) or not step > 0 or b < a:
            raise RailcorrError(
                f'{where} "{key}": step = {_toml(step)}: must be > 0, with stop >= start'
            )
        n = int(math.floor((b - a) / step * (1 + 1e-12) + 1e-9)) + 1
        return [float(a + i * step) for i in range(n)]
    if not isinstance(v, list) or not v:
        raise RailcorrError(
            f'{where} "{key}" = {_toml(v)}: must be a non-empty list of values or a range '
            "{start, stop, num}"
        )
    if any(isinstance(x, list | dict) for x in v):
        raise RailcorrError(f'{where} "{key}": values must be numbers, strings or booleans')
    return v


def _check_key(key: str) -> None:
    section, _, name = key.partition(".")
    if not section or not name or "." in name:
        raise ScenarioError(
            f'sweep key "{key}": must be "section.key", e.g. "pad.stiffness_vertical"'
        )


def _point_scenario(base: Scenario, changes: dict[str, Any]) -> Scenario:
    nested: dict[str, dict[str, Any]] = {}
    for key, value in changes.items():
        section, _, name = key.partition(".")
        nested.setdefault(section, {})[name] = value
    try:
        return base.replace(**nested)
    except ScenarioError as e:
        point = ", ".join(f"{k} = {_toml(v)}" for k, v in changes.items())
        raise ScenarioError(f"sweep point ({point}): {e}") from None


def load_sweep(source: str | Path | dict) -> Sweep:
    """Reads and checks a sweep (a TOML file or a dict of the same layout): every point's
    scenario and the kind's options, before anything runs. One-line errors."""
    if isinstance(source, dict):
        doc, where, root, text = source, "sweep", Path.cwd(), json.dumps(source)
    else:
        path = Path(source)
        if not path.exists():
            raise RailcorrError(f"{path}: no such sweep file")
        text = path.read_text()
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise RailcorrError(f"{path}: not valid TOML: {e}") from None
        where, root = str(path), path.parent
    allowed = {"scenario", "kind", "options", "grid", "zip"}
    unknown = sorted(set(doc) - allowed)
    if unknown:
        raise RailcorrError(
            f"{where}: unknown key(s) {', '.join(unknown)}; allowed: " + ", ".join(sorted(allowed))
        )
    name = doc.get("kind", "receptance")
    if name not in KINDS:
        raise RailcorrError(f'{where}: kind = "{name}": must be one of ' + ", ".join(KINDS))
    kind = KINDS[name]
    options = _options(where, kind, doc.get("options", {}))
    source_sc = doc.get("scenario", "jin2006")
    if not isinstance(source_sc, str):
        raise RailcorrError(
            f"{where}: scenario = {_toml(source_sc)}: must be a preset or a file name"
        )
    candidate = root / source_sc
    base = load_scenario(candidate if candidate.is_file() else source_sc)
    dims: list[tuple[str, dict[str, list]]] = []
    seen: set[str] = set()
    for section in ("grid", "zip"):
        table = doc.get(section, {})
        if not isinstance(table, dict):
            raise RailcorrError(f"{where}: [{section}] must be a table of scenario keys")
        lists = {}
        for key, v in table.items():
            _check_key(key)
            if key in seen:
                raise RailcorrError(f'{where}: "{key}" is given twice (in [grid] and [zip])')
            seen.add(key)
            lists[key] = _values(f"{where}: [{section}]", key, v)
        if section == "grid":
            dims.extend((dim_name(k), {k: vals}) for k, vals in lists.items())
        elif lists:
            lengths = {k: len(vals) for k, vals in lists.items()}
            if len(set(lengths.values())) > 1:
                raise RailcorrError(
                    f"{where}: [zip] lists must have one length; got "
                    + ", ".join(f"{k}: {n}" for k, n in lengths.items())
                )
            dims.append(("case", lists))
    if not dims:
        raise RailcorrError(
            f"{where}: the sweep is empty: give [grid] (every combination) or [zip] (lists "
            "varied together) with at least one scenario key and its values"
        )
    shape = [len(next(iter(keys.values()))) for _, keys in dims]
    points = []
    for index in np.ndindex(*shape):
        changes = {}
        for (_, keys), i in zip(dims, index, strict=True):
            for k, vals in keys.items():
                changes[k] = vals[i]
        points.append(Point(tuple(int(i) for i in index), changes, _point_scenario(base, changes)))
    for n, p in enumerate(points):
        p.id = f"{n:04d}-{_hash(kind.name, options, p.scenario)}"
    return Sweep(base, kind, options, dims, points, text)


def _options(where: str, kind: Kind, given) -> dict[str, Any]:
    if not isinstance(given, dict):
        raise RailcorrError(f"{where}: [options] must be a table")
    unknown = sorted(set(given) - set(kind.options))
    if unknown:
        allowed = ", ".join(kind.options) or "none"
        raise RailcorrError(
            f'{where}: [options] {", ".join(unknown)}: unknown for kind = "{kind.name}" '
            f"(allowed: {allowed})"
        )
    out = {}
    for key, opt in kind.options.items():
        v = given.get(key, opt.default)
        unit = "" if opt.unit in ("", "-") else f" {opt.unit}"
        if v is not None:
            if opt.kind is float and isinstance(v, int) and not isinstance(v, bool):
                v = float(v)
            if not isinstance(v, opt.kind) or (isinstance(v, bool) and opt.kind is not bool):
                raise RailcorrError(
                    f"{where}: options.{key} = {_toml(v)}{unit}: must be "
                    f"{_TYPE_NAMES.get(opt.kind, opt.kind.__name__)}"
                )
        err = opt.check(v)
        if err:
            raise RailcorrError(f"{where}: options.{key} = {_toml(v)}{unit}: {err}")
        out[key] = v
    if out.get("start") is not None and out.get("end") is not None and out["end"] <= out["start"]:
        raise RailcorrError(
            f"{where}: options.end = {out['end']} m: must be greater than options.start = "
            f"{out['start']} m"
        )
    return out


def _hash(kind: str, options: dict, sc: Scenario) -> str:
    text = json.dumps([kind, options, json.loads(sc.to_json())], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:10]


# ---------------------------------------------------------------- running


@dataclass
class PointResult:
    """What a worker sends back for a point: the full results and the per-point quantities, or
    the error; and the seconds it ran."""

    full: xr.Dataset | None
    reduced: xr.Dataset | None
    error: str
    seconds: float


def run_point(
    run: Callable,
    reduce: Callable,
    scenario_json: str,
    name: str,
    options: dict,
    write_to: str | None = None,
) -> PointResult:
    """Runs one point (on a worker): never raises; an error is returned as one line. With
    ``write_to`` (a local cluster: the same file system) the worker writes the full results
    there itself and sends back only the per-point quantities."""
    t0 = time.perf_counter()
    try:
        sc = Scenario(json.loads(scenario_json), name=name)
        full = run(sc, options)
        reduced = reduce(full)
        if write_to is not None:
            write_netcdf(full, Path(write_to))
            full = None
        return PointResult(full, reduced, "", time.perf_counter() - t0)
    except Exception as e:  # noqa: BLE001 - a failing point is recorded and the sweep goes on
        msg = _error_line(e)
        return PointResult(None, None, msg, time.perf_counter() - t0)


def _error_line(e: BaseException) -> str:
    """A failed point's error in one line: railcorr's own refusals as they read, anything else
    with the name of the exception (it says what went wrong where the message alone does not)."""
    text = str(e) if isinstance(e, RailcorrError | ScenarioError) else f"{type(e).__name__}: {e}"
    return " ".join(text.split())


def _point_dir(out: Path, p: Point) -> Path:
    return out / "points" / p.id


def _write_point(out: Path, sweep: Sweep, p: Point, r: PointResult) -> None:
    d = _point_dir(out, p)
    d.mkdir(parents=True, exist_ok=True)
    if r.error:
        (d / "error.txt").write_text(r.error + "\n")
        return
    (d / "error.txt").unlink(missing_ok=True)
    if r.full is not None:  # else the worker wrote it
        write_netcdf(r.full, d / sweep.kind.file)
    reduced = r.reduced.copy()
    reduced.attrs = {
        "point": json.dumps(p.changes),
        "point_seconds": r.seconds,
        "point_id": p.id,
    }
    write_netcdf(reduced, d / "point.nc")  # last: its presence says the point is done


def _read_point(out: Path, p: Point) -> PointResult | None:
    f = _point_dir(out, p) / "point.nc"
    if not f.exists():
        return None
    try:
        ds = open_results(f)
    except RailcorrError:
        return None
    return PointResult(None, ds, "", float(ds.attrs.get("point_seconds", math.nan)))


def check_cluster(scheduler: str | None, workers: int | None) -> None:
    """Refuses in one line both a scheduler and a number of workers: the workers are those of
    the local cluster, which a scheduler's address replaces (its workers are its own)."""
    if scheduler and workers is not None:
        raise RailcorrError(
            f"--workers {workers} and --scheduler {scheduler}: --workers sizes the local Dask "
            "cluster, --scheduler uses a running scheduler's workers instead; give one of them"
        )


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int | None):
    import logging

    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as e:
            raise RailcorrError(f"--scheduler {scheduler}: cannot connect ({e})") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = int(workers or os.cpu_count() or 1)
    # Processes, one thread each: a point holds the GIL in its Python parts, and the engine
    # parallelises inside (rayon) where it can.
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def sweep(
    source: str | Path | dict | Sweep,
    out: str | Path | None = "out-sweep",
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> xr.Dataset:
    """Runs a sweep (a sweep file, or a dict of its layout) on Dask and returns the gathered
    Dataset (also written to OUT/sweep.nc, each point to OUT/points/). ``out=None``: keep
    nothing on disk. ``workers``: size of the local cluster (default: the machine's cores);
    ``scheduler``: the address of a running Dask scheduler instead. ``progress(done, total)``
    is called as points finish. A kind whose point already uses every core (receptance)
    defaults to one worker."""
    from dask.distributed import as_completed

    check_cluster(scheduler, workers)
    sw = source if isinstance(source, Sweep) else load_sweep(source)  # checked before running
    out_dir = Path(out) if out is not None else None
    results: dict[str, PointResult] = {}
    if out_dir is not None:
        for p in sw.points:
            r = _read_point(out_dir, p)
            if r is not None:
                results[p.id] = r
    total = len(sw.points)
    if progress:
        progress(len(results), total)
    todo = [p for p in sw.points if p.id not in results]
    t_sweep = time.perf_counter()
    t_cluster = 0.0
    if todo:
        if workers is None and sw.kind.parallel_inside:
            workers = 1
        with _client(scheduler, workers) as client:
            t_cluster = time.perf_counter() - t_sweep
            futures = {
                client.submit(
                    run_point,
                    sw.kind.run,
                    sw.kind.reduce,
                    p.scenario.to_json(),
                    p.scenario.name,
                    sw.options,
                    # A local cluster shares this file system: its workers write the full
                    # results; a remote one sends them back to be written here.
                    write_to=(
                        str((_point_dir(out_dir, p) / sw.kind.file).resolve())
                        if out_dir is not None and not scheduler
                        else None
                    ),
                    pure=False,
                    key=f"railcorr-point-{p.id}-{time.time_ns()}",
                ): p
                for p in todo
            }
            for fut in as_completed(futures):
                p = futures.pop(fut)
                try:
                    r = fut.result()
                except Exception as e:  # noqa: BLE001 - e.g. a worker that died
                    r = PointResult(None, None, _error_line(e), 0.0)
                if out_dir is not None:
                    _write_point(out_dir, sw, p, r)
                results[p.id] = PointResult(None, r.reduced, r.error, r.seconds)
                if progress:
                    progress(len(results), total)
    ds = gather(sw, results)
    ds.attrs["sweep_seconds"] = time.perf_counter() - t_sweep
    ds.attrs["cluster_start_seconds"] = t_cluster
    ds.attrs["points_run"] = len(todo)
    if out_dir is not None:
        write_netcdf(ds, out_dir / "sweep.nc")
    return ds


def gather(sw: Sweep, results: dict[str, PointResult]) -> xr.Dataset:
    """One Dataset over the sweep's dimensions: each per-point quantity, the error of each point
    ("" if none), its run time and its directory name."""
    shape = tuple(len(next(iter(keys.values()))) for _, keys in sw.dims)
    names = tuple(n for n, _ in sw.dims)
    template = next((r.reduced for r in results.values() if r.reduced is not None), None)
    data: dict[str, Any] = {}
    if template is not None:
        for v, da in template.data_vars.items():
            arr = np.full(shape + da.shape, np.nan if da.dtype.kind == "f" else 0, dtype=da.dtype)
            for p in sw.points:
                r = results.get(p.id)
                if r is not None and r.reduced is not None:
                    arr[p.index] = r.reduced[v].values
            data[v] = (names + da.dims, arr, da.attrs)
    err = np.full(shape, "", dtype=object)
    secs = np.full(shape, np.nan)
    ids = np.full(shape, "", dtype=object)
    for p in sw.points:
        r = results.get(p.id)
        ids[p.index] = p.id
        if r is None:
            err[p.index] = "not run"
            continue
        err[p.index] = r.error
        secs[p.index] = r.seconds
    data["error"] = (names, err.astype(str), {"long_name": "why the point failed ('' if it ran)"})
    data["point_seconds"] = (names, secs, {"units": "s", "long_name": "run time of the point"})
    data["point_id"] = (names, ids.astype(str), {"long_name": "directory under points/"})
    coords: dict[str, Any] = {}
    for name, keys in sw.dims:
        for k, vals in keys.items():
            if name == "case":
                coords[dim_name(k)] = ("case", vals, {"long_name": k})
            else:
                coords[name] = (name, vals, {"long_name": k})
    if "case" in names:
        coords["case"] = ("case", np.arange(shape[names.index("case")]))
    if template is not None:
        for c, da in template.coords.items():
            if c not in coords:
                coords[c] = da
    ds = xr.Dataset(data, coords=coords)
    stamp(ds, sw.base, "sweep")
    ds.attrs.update(
        {
            "sweep_kind": sw.kind.name,
            "sweep_dims": ", ".join(names),
            "swept_keys": ", ".join(sw.keys),
            "sweep_options": json.dumps(sw.options),
            "sweep_file": sw.text,
            "points": len(sw.points),
            "points_failed": int(sum(1 for p in sw.points if err[p.index])),
        }
    )
    return ds


__all__ = [
    "KINDS",
    "Kind",
    "Option",
    "check_cluster",
    "gather",
    "load_sweep",
    "register",
    "sweep",
]
