"""Golden scalars of the default preset: reference values with the date each was recorded.

An unintended change to the physics changes one of these; an intended one is recorded here with
its date and reason. The values are railcorr's own (regression), not the paper's: the physics is
validated elsewhere (docs/validation.md). Relative tolerance 1e-6 (round-off of a rebuild, not
modelling error).
"""

import numpy as np
import pytest
import railcorr
import railcorr.geometry
from railcorr import _core

RTOL = 1e-6

# value, date, why
GOLDEN = {
    "static_wheel_load_N": (55917.0, "2026-12-12", "first recorded: (M_c + M_t + 2 M_w) g / 4"),
    "receptance_vertical_mid_span_100Hz_m_per_N": (6.010284436775101e-09, "2026-12-12", "first"),
    "receptance_vertical_mid_span_1000Hz_m_per_N": (6.283616079669446e-10, "2026-12-12", "first"),
    "receptance_lateral_above_sleeper_500Hz_m_per_N": (
        7.342263338607611e-09,
        "2026-12-12",
        "first",
    ),
    "lowest_natural_frequency_Hz": (41.916029867341855, "2026-12-12", "first"),
    "flange_contact_onset_m": (0.010717752952400586, "2026-12-12", "first: S1002/UIC60, 1353 mm"),
}


@pytest.fixture(scope="module")
def values():
    sc = railcorr.load_scenario("jin2006")
    ds = railcorr.receptance(sc, frequencies=np.array([100.0, 500.0, 1000.0]))
    vert = ds["receptance_magnitude"].sel(direction="vertical", position="mid_span").values
    lat = ds["receptance_magnitude"].sel(direction="lateral", position="above_sleeper").values
    return {
        "static_wheel_load_N": float(_core.vehicle_static(sc.to_json())["static_wheel_load"]),
        "receptance_vertical_mid_span_100Hz_m_per_N": float(vert[0]),
        "receptance_vertical_mid_span_1000Hz_m_per_N": float(vert[2]),
        "receptance_lateral_above_sleeper_500Hz_m_per_N": float(lat[1]),
        "lowest_natural_frequency_Hz": float(ds["natural_frequency"].values[0]),
        "flange_contact_onset_m": float(railcorr.geometry.flange_contact_onset(sc)),
    }


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_value(values, name):
    expected, date, why = GOLDEN[name]
    assert values[name] == pytest.approx(expected, rel=RTOL), f"{name} (recorded {date}: {why})"
