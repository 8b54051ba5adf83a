"""Wheel and rail profiles, wheelset-track contact geometry and Shen-Hedrick-Elkins creep forces.

The physics is in the engine (``crates/railcorr/src/geometry/``, ``creep/``); this module
converts to numpy / xarray. SI units; track frame x forward, y to the right, z down; wheels
``left`` (y < 0) and ``right``; two candidate contact points per wheel, ``tread`` and ``flange``
(the minimum gap over each zone of the wheel profile).
"""

from __future__ import annotations

import functools

import numpy as np
import xarray as xr

from railcorr import _core
from railcorr.errors import RailcorrError
from railcorr.scenario import Scenario, load_scenario

WHEELS = ["left", "right"]
POINTS = ["tread", "flange"]

_UNITS = {
    "gap": "m",
    "wheel_y": "m",
    "rail_y": "m",
    "track_y": "m",
    "track_z": "m",
    "x": "m",
    "rolling_radius": "m",
    "contact_angle": "rad",
    "curv_wheel_x": "1/m",
    "curv_wheel_y": "1/m",
    "curv_rail_y": "1/m",
    "a_unit": "m N^-1/3",
    "b_unit": "m N^-1/3",
    "hertz_constant": "N/m^1.5",
    "kalker": "-",
}
_DOCS = {
    "gap": "normal gap (undeformed distance along the contact normal); 0 at rigid contact",
    "wheel_y": "lateral coordinate of the point on the wheel profile (flange side negative)",
    "rail_y": "lateral coordinate of the point on the inclined rail profile (gauge side negative)",
    "track_y": "lateral position of the point in the track frame (y right)",
    "track_z": "vertical position of the point in the track frame (z down, 0 at the rail top)",
    "x": "longitudinal position of the point ahead of the axle",
    "rolling_radius": "distance of the point from the axle",
    "contact_angle": "angle of the common tangent to the horizontal, positive towards the flange",
    "curv_wheel_x": "wheel principal curvature along the rolling direction, cos(delta_w)/r",
    "curv_wheel_y": "wheel profile curvature, convex positive",
    "curv_rail_y": "rail profile curvature, convex positive",
    "a_unit": "Hertz semi-axis along x at 1 N (a = a_unit N^(1/3))",
    "b_unit": "Hertz semi-axis across at 1 N (b = b_unit N^(1/3))",
    "hertz_constant": "Hertz constant C_H, N = C_H delta^1.5",
    "kalker": "Kalker's creep coefficients C11, C22, C23, C33",
}


def _wrap(err: Exception) -> RailcorrError:
    return RailcorrError(str(err))


def profile(name_or_path: str, kind: str = "wheel", at=None) -> xr.Dataset:
    """A wheel or rail profile: a built-in name (wheels ``"S1002"``, ``"LMA"``; rails ``"UIC60"``,
    ``"CHN60"``) or a file path.

    SIMPACK ``.prw``/``.prr`` files (header flags applied) or two columns ``y z`` in mm. Returns
    the points (``z`` over ``y``, m, z down, flange / gauge side at negative y) and, at ``at``
    (m; default the points), the spline's ``z_at``, ``slope_at`` and ``curvature_at``.
    """
    if kind not in ("wheel", "rail"):
        raise RailcorrError(f'kind = "{kind}": must be "wheel" or "rail"')
    at = np.zeros(0) if at is None else np.atleast_1d(np.asarray(at, dtype=float))
    try:
        d = _core.geometry_profile(str(name_or_path), kind, at)
    except ValueError as e:
        raise _wrap(e) from None
    ds = xr.Dataset(
        {
            "z": (("y",), d["z"], {"units": "m", "long_name": "profile height, positive down"}),
            "z_at": (("at",), d["z_at"], {"units": "m"}),
            "slope_at": (("at",), d["slope_at"], {"units": "-"}),
            "curvature_at": (("at",), d["curvature_at"], {"units": "1/m"}),
        },
        coords={"y": ("y", d["y"], {"units": "m"}), "at": ("at", d["at"], {"units": "m"})},
        attrs={
            "name": d["name"],
            "kind": kind,
            "source": d["source"],
            "flange_back_y": d["flange_back_y"],
            "built_in_inclination": d["built_in_inclination"],
        },
    )
    return ds


# What each built-in profile stands in for: the paper's vehicle has the LM wheel (no public
# definition) and its track the Chinese 60 kg/m rail (built in as CHN60).
_STANDS_IN_FOR = {
    "S1002": "the paper's LM wheel",
    "LMA": "the paper's LM wheel",
    "UIC60": "the paper's Chinese 60 kg/m rail",
}


def _substitution(wheel: str, rail: str) -> str:
    parts = [f"{n} stands in for {_STANDS_IN_FOR[n]}" for n in (wheel, rail) if n in _STANDS_IN_FOR]
    return "; ".join(parts) if parts else "none"


def _dataset(d: dict, sc: Scenario, method: str) -> xr.Dataset:
    n = d["lateral_shift"].size
    data = {
        "roll": (
            ("case",),
            d["roll"],
            {"units": "rad", "long_name": "wheelset roll (right down +)"},
        ),
        "vertical": (
            ("case",),
            d["vertical"],
            {"units": "m", "long_name": "wheelset centre height, z down, from -r0"},
        ),
        "yaw": (("case",), d["yaw"], {"units": "rad"}),
    }
    for k, unit in _UNITS.items():
        if k == "kalker":
            data[k] = (
                ("case", "wheel", "point", "coefficient"),
                d[k],
                {"units": unit, "long_name": _DOCS[k]},
            )
        else:
            data[k] = (("case", "wheel", "point"), d[k], {"units": unit, "long_name": _DOCS[k]})
    gap = d["gap"]
    active = np.where(gap[:, :, 1] < gap[:, :, 0], 1, 0)
    rr = np.take_along_axis(d["rolling_radius"], active[:, :, None], axis=2)[:, :, 0]
    ca = np.take_along_axis(d["contact_angle"], active[:, :, None], axis=2)[:, :, 0]
    data["active_point"] = (
        ("case", "wheel"),
        active,
        {"long_name": "0 tread, 1 flange: the point with the smaller gap"},
    )
    data["rolling_radius_difference"] = (
        ("case",),
        rr[:, 1] - rr[:, 0],
        {"units": "m", "long_name": "r_right - r_left of the active points"},
    )
    data["active_contact_angle"] = (("case", "wheel"), ca, {"units": "rad"})
    ds = xr.Dataset(
        data,
        coords={
            "lateral_shift": ("case", d["lateral_shift"], {"units": "m"}),
            "case": np.arange(n),
            "wheel": WHEELS,
            "point": POINTS,
            "coefficient": ["C11", "C22", "C23", "C33"],
        },
        attrs={
            "kind": "geometry",
            "method": method,
            "wheel_profile": d["wheel_name"],
            "rail_profile": d["rail_name"],
            "profile_source": d["wheel_source"],
            "rail_profile_source": d["rail_source"],
            "profile_substitution": _substitution(d["wheel_name"], d["rail_name"]),
            "gauge": sc["curve"]["gauge"],
            "rail_inclination": sc["curve"]["rail_inclination"],
            "back_to_back": sc["vehicle"]["back_to_back"],
            "nominal_rolling_radius": sc["vehicle"]["nominal_rolling_radius"],
            "rail_origin_y": d["rail_origin_y"],
            "wheel_origin_u": d["wheel_origin_u"],
            "flange_zone_y": d["flange_zone_y"],
        },
    )
    return (
        ds.swap_dims({"case": "lateral_shift"}) if np.unique(d["lateral_shift"]).size == n else ds
    )


def _arrays(lateral_shifts, yaw, roll):
    y = np.atleast_1d(np.asarray(lateral_shifts, dtype=float))
    if y.ndim != 1 or y.size == 0 or not np.all(np.isfinite(y)):
        raise RailcorrError("lateral_shifts: must be a non-empty 1-D array of finite values (m)")
    yaws = np.broadcast_to(np.asarray(yaw, dtype=float), y.shape).copy()
    rolls = (
        np.zeros(0)
        if roll is None
        else np.broadcast_to(np.asarray(roll, dtype=float), y.shape).copy()
    )
    if not np.all(np.isfinite(yaws)) or not np.all(np.isfinite(rolls)):
        raise RailcorrError("yaw, roll: must be finite (rad)")
    return y, yaws, rolls


def wheelset_contact(
    scenario: str | Scenario = "jin2006", lateral_shifts=0.0, yaw=0.0, roll=None
) -> xr.Dataset:
    """Contact geometry of a wheelset at ``lateral_shifts`` (m, y right) and ``yaw`` (rad).

    With ``roll=None`` the rigid contact constraint is solved (roll and vertical position such
    that both wheels touch); with ``roll`` given (rad) the gap function at that roll, the
    vertical position closing the smaller of the two wheels' gaps. Direct computation from the
    profiles (the table used in the time loop is :func:`table_lookup`).
    """
    sc = load_scenario(scenario)
    y, yaws, rolls = _arrays(lateral_shifts, yaw, roll)
    try:
        d = _core.geometry_wheelset_contact(sc.to_json(), y, yaws, rolls)
    except ValueError as e:
        raise _wrap(e) from None
    return _dataset(d, sc, "direct, rigid contact" if roll is None else "direct, imposed roll")


def table_lookup(
    scenario: str | Scenario = "jin2006",
    lateral_shifts=0.0,
    yaw=0.0,
    y_max=12e-3,
    ny=241,
    yaw_max=0.0,
    npsi=1,
) -> xr.Dataset:
    """The precomputed contact table (y in +-y_max with ny points, yaw in +-yaw_max with npsi
    points) interpolated at ``lateral_shifts`` and ``yaw``;
    attrs["build_seconds"] is its build time."""
    sc = load_scenario(scenario)
    y, yaws, _ = _arrays(lateral_shifts, yaw, None)
    try:
        d = _core.geometry_table_lookup(
            sc.to_json(), float(y_max), int(ny), float(yaw_max), int(npsi), y, yaws
        )
    except (ValueError, OverflowError) as e:
        raise _wrap(e) from None
    ds = _dataset(d, sc, f"table {ny} x {npsi}, bilinear")
    ds.attrs["build_seconds"] = d["build_seconds"]
    return ds


def flange_contact_onset(scenario: str | Scenario = "jin2006", side: str = "right") -> float:
    """Lateral shift (m, magnitude) at which the ``side`` wheel's flange first touches (yaw 0)."""
    if side not in WHEELS:
        raise RailcorrError(f'side = "{side}": must be "left" or "right"')
    sc = load_scenario(scenario)
    try:
        return float(
            _core.geometry_flange_contact_onset(sc.to_json(), 1.0 if side == "right" else -1.0)
        )
    except ValueError as e:
        raise _wrap(e) from None


def equivalent_conicity(scenario: str | Scenario = "jin2006", amplitude: float = 3e-3) -> float:
    """Equivalent conicity tan(gamma_e) (-) of the scenario's wheelset on its track at the lateral
    amplitude ``amplitude`` (m; EN 15302 and the TSI use 3 mm), by EN 15302 Annex B: the cone
    whose Klingel wavelength equals that of the kinematic oscillation on the rolling-radius
    difference of the real profiles (zero yaw)."""
    sc = load_scenario(scenario)
    try:
        return float(_core.geometry_equivalent_conicity(sc.to_json(), float(amplitude)))
    except (ValueError, TypeError) as e:
        raise _wrap(e) from None


@functools.cache
def _creep_model(model: str, poisson: float):
    return _core.CreepModel(model, poisson)


def creep_forces(
    xi: float,
    eta: float,
    phi: float,
    normal_load: float,
    a: float,
    b: float,
    shear_modulus: float = 7.8125e10,
    poisson: float = 0.3,
    friction: float = 0.3,
    model: str = "shen-hedrick-elkins",
) -> dict[str, float]:
    """Creep forces on the wheel of a tangential-force model of the dynamics
    (``contact.creep_model``: "shen-hedrick-elkins", "fastsim", "kalker-table"; Kalker's sign
    convention: positive creepage, negative force): ``fx``, ``fy`` (N), ``mz`` (N m) and the
    ``saturation`` (SHE: F/F'; the others: |F| / |F'| of the linear theory)."""
    args = [float(v) for v in (xi, eta, phi, normal_load, a, b, shear_modulus, poisson, friction)]
    try:
        if model == "shen-hedrick-elkins":
            fx, fy, mz, eps = _core.creep_forces_she(*args)
        else:
            fx, fy, mz, eps = _creep_model(model, float(poisson)).forces(*args)
    except ValueError as e:
        raise _wrap(e) from None
    return {"fx": fx, "fy": fy, "mz": mz, "saturation": eps}


def creep_forces_exact(
    xi: float,
    eta: float,
    phi: float,
    normal_load: float,
    a: float,
    b: float,
    shear_modulus: float = 7.8125e10,
    poisson: float = 0.3,
    friction: float = 0.3,
    resolution: tuple[int, int] = (10, 20),
) -> dict[str, float]:
    """Kalker's exact theory at one Hertzian patch, as the "kalker-table" model computes its
    nodes (steady solves with ``resolution`` = (n1, n2) elements across the ellipse,
    Richardson-extrapolated): ``fx``, ``fy`` (N), ``mz`` (N m)."""
    args = [float(v) for v in (xi, eta, phi, normal_load, a, b, shear_modulus, poisson, friction)]
    try:
        fx, fy, mz = _core.creep_forces_exact(*args, resolution=tuple(int(n) for n in resolution))
    except (ValueError, OverflowError) as e:
        raise _wrap(e) from None
    return {"fx": fx, "fy": fy, "mz": mz}


__all__ = [
    "creep_forces",
    "creep_forces_exact",
    "equivalent_conicity",
    "flange_contact_onset",
    "profile",
    "table_lookup",
    "wheelset_contact",
]
