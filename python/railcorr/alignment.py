"""Track alignment: tangent, transition curve and circular curve (paper Section 2.1).

Curvature, superelevation (cant) and their rates along the track, computed by the engine
(``crates/railcorr/src/track/alignment.rs``; equations in docs/model.md, "Alignment").
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railcorr import _core
from railcorr.errors import RailcorrError
from railcorr.scenario import Scenario, load_scenario

ZONES = ("tangent", "transition", "circular")

_VARIABLES = {
    "curvature": ("1/m", "curvature 1/R, positive for a curve to the right"),
    "curvature_rate": ("1/m^2", "d(1/R)/ds"),
    "heading": ("rad", "heading of the track tangent from the initial tangent"),
    "superelevation": ("m", "height of the outer rail above the inner rail"),
    "phi_se": ("rad", "superelevation angle, sin(phi_se) = h / (2 a_0), signed as the curvature"),
    "dphi_se_ds": ("rad/m", "d(phi_se)/ds"),
    "d2phi_se_ds2": ("rad/m^2", "d2(phi_se)/ds2 (finite: ramp ends rounded)"),
    "rise": ("m", "rise of the track centre line above the inner rail, h / 2"),
    "uncompensated_acc": ("m/s^2", "lateral acceleration not compensated by the cant"),
    "cant_deficiency": ("m", "cant deficiency 2 a_0 * uncompensated_acc / g"),
}


def alignment(scenario: Scenario | str | dict = "jin2006", s=None, step: float = 0.1) -> xr.Dataset:
    """The alignment along the track as an ``xarray.Dataset`` over ``distance`` (m).

    ``s``: distances from the start of the tangent (m); by default the whole alignment every
    ``step`` metres. Units are in each variable's ``attrs["units"]``.
    """
    sc = load_scenario(scenario)
    if s is None:
        if not (np.isfinite(step) and step > 0):
            raise RailcorrError(f"step = {step} m: must be > 0")
        total = _core.alignment(sc.to_json(), np.zeros(1))["total_length"]
        s = np.arange(0.0, total + 0.5 * step, step)
    s = np.ascontiguousarray(np.atleast_1d(np.asarray(s, dtype=float)))
    if s.ndim != 1 or not np.all(np.isfinite(s)):
        raise RailcorrError("s: distances must be a 1-D array of finite numbers (m)")
    out = _core.alignment(sc.to_json(), s)
    data = {
        name: ("distance", out[name], {"units": unit, "long_name": doc})
        for name, (unit, doc) in _VARIABLES.items()
    }
    data["zone"] = ("distance", np.asarray(ZONES)[out["zone"]], {"units": "-"})
    ds = xr.Dataset(data, coords={"distance": ("distance", s, {"units": "m"})})
    ds.attrs.update(
        total_length=out["total_length"],
        transition_start=out["transition_start"],
        transition_end=out["transition_end"],
        curve_direction=sc["curve"]["direction"],
        units="SI",
    )
    return ds


__all__ = ["ZONES", "alignment"]
