"""Scenario values written with their unit (python/railcorr/units.py, pint): converted to the
key's SI unit, refused in one line when of the wrong dimension; plain numbers unchanged."""

import subprocess
import sys

import pytest
import railcorr
from railcorr.errors import ScenarioError


def test_values_with_units_load_as_their_si_values(tmp_path):
    f = tmp_path / "units.toml"
    f.write_text(
        'preset = "jin2006"\n'
        '[operation]\nspeed = "80 km/h"\n'
        '[pad]\nstiffness_vertical = "78 MN/m"\n'
        '[contact]\nshear_modulus = "78.125 GPa"\nhertz_constant = "1.13e11 N/m^1.5"\n'
        '[vehicle]\ncar_roll_inertia = "38 t m^2"\n'
    )
    sc = railcorr.load_scenario(f)
    ref = railcorr.load_scenario("jin2006")
    assert sc["operation"]["speed"] == ref["operation"]["speed"]  # 80 / 3.6, the same bits
    assert sc["pad"]["stiffness_vertical"] == 78e6
    assert sc["contact"]["shear_modulus"] == ref["contact"]["shear_modulus"]
    assert sc["contact"]["hertz_constant"] == ref["contact"]["hertz_constant"]
    assert sc["vehicle"]["car_roll_inertia"] == ref["vehicle"]["car_roll_inertia"]
    # and from Python
    assert ref.replace(operation={"speed": "30 km/h"})["operation"]["speed"] == pytest.approx(
        30 / 3.6, rel=1e-15
    )


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("80 km", "of dimension [length], the key needs [length] / [time] (SI unit m/s)"),
        ("80 kmh", "not a number with a unit"),
        ("0.3", "a pure number, the key needs [length] / [time]"),
    ],
)
def test_a_value_of_the_wrong_dimension_is_one_line(value, says):
    with pytest.raises(ScenarioError) as e:
        railcorr.load_scenario("jin2006").replace(operation={"speed": value})
    msg = str(e.value)
    assert msg.startswith(f'operation.speed = "{value}": ') and says in msg, msg
    assert "\n" not in msg


def test_the_command_refuses_a_wrong_unit_before_it_runs(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('preset = "jin2006"\n[operation]\nspeed = "80 km"\n')
    r = subprocess.run(
        [sys.executable, "-m", "railcorr.cli", "run", str(f), "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "operation.speed" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "out").exists()
