"""Bad input to the rolling-contact solver gives one clear RailcorrError, and the CLI runs the
example cases (examples are tests)."""

import re
from pathlib import Path

import numpy as np
import pytest
from railcorr import contact
from railcorr.commands.contact import contact_command
from railcorr.errors import RailcorrError
from rich.console import Console

G = contact.Grid(nx=21, ny=21, dx=0.8e-3, dy=0.8e-3)
ROOT = Path(__file__).resolve().parents[1]


def railcorr_kind(path):
    from railcorr.results import open_results

    return open_results(path).attrs["kind"]


@pytest.mark.parametrize(
    "kw,words",
    [
        (dict(hertz=(6e-3, 5e-3), normal_load=-5.0), "normal_load"),
        (dict(hertz=(6e-3, 5e-3), normal_load=56e3, friction=0.0), "friction"),
        (dict(hertz=(6e-3, 5e-3), normal_load=56e3, friction=(0.3, -0.1)), "friction"),
        (dict(hertz=(12e-3, 5e-3), normal_load=56e3), "edge"),
        (dict(gap=np.zeros((5, 5)), normal_load=56e3), "shape"),
        (dict(gap=np.full((21, 21), np.nan), normal_load=56e3), "NaN"),
        (dict(hertz=(6e-3, 5e-3), approach=1e-5), "normal_load"),
        (dict(hertz=(6e-3, 5e-3), normal_load=56e3, method="exact"), "method"),
        (dict(hertz=(6e-3, 5e-3), normal_load=56e3, rolling_step=-1e-3), "rolling_step"),
        (
            dict(hertz=(6e-3, 5e-3), normal_load=56e3, rolling_step=0.8e-3, method="fastsim"),
            "steady",
        ),
    ],
)
def test_bad_input_is_one_clear_error(kw, words):
    with pytest.raises(RailcorrError, match=words):
        contact.solve(grid=G, **kw)


def test_bad_material_and_grid():
    with pytest.raises(RailcorrError, match="poisson"):
        contact.solve(
            grid=G, hertz=(6e-3, 5e-3), normal_load=56e3, material=contact.Material(78e9, 0.6)
        )
    with pytest.raises(RailcorrError, match="dx"):
        contact.solve(
            grid=contact.Grid(nx=21, ny=21, dx=-1e-3), hertz=(6e-3, 5e-3), normal_load=56e3
        )


def test_non_convergence_is_reported():
    with pytest.warns(RuntimeWarning, match="did not converge"):
        r = contact.solve(
            grid=G, hertz=(6e-3, 5e-3), normal_load=56e3, creepage=(1e-3, 0, 0), max_iterations=2
        )
    assert not r.converged


@pytest.mark.parametrize("case", sorted((ROOT / "examples" / "contact").glob("*.toml")))
def test_example_cases_run(case, tmp_path):
    console = Console(record=True, width=150)
    contact_command(case, tmp_path, console)
    text = console.export_text()
    assert "converged" in text and "NOT" not in text
    assert (tmp_path / "contact.nc").exists()
    assert railcorr_kind(tmp_path / "contact.nc") == "contact"
    for f in ("pressure", "traction", "stick_slip", "frictional_work"):
        assert (tmp_path / f"{f}.png").exists()


HERTZ = (ROOT / "examples" / "contact" / "hertz_steady.toml").read_text()


def _case(tmp_path, text):
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "old,new,words",
    [
        (
            "friction = 0.3",
            "frcition = 1",
            '[tangential] has an unknown key "frcition" (did you '
            'mean "friction"?); allowed in [tangential]: "creepage", "shift", "friction"',
        ),
        ("nx = 21", "nxx = 21", '[grid] has an unknown key "nxx" (did you mean "nx"?)'),
        (
            "poisson = 0.3",
            "poison = 0.3",
            '[material] has an unknown key "poison" (did you mean '
            '"poisson"?); allowed in [material]: "shear_modulus", "poisson", "coupling"',
        ),
        ("load = 56e3", "lod = 56e3", '[normal] has an unknown key "lod"'),
        (
            "hertz = [6e-3, 5e-3]",
            'hertz = [6e-3, 5e-3]\nfiles = "g.npy"',
            '[gap] has an unknown key "files" (did you mean "file"?)',
        ),
        (
            "tolerance = 1e-8",
            "tol = 1e-8",
            '[solver] has an unknown key "tol"; allowed in [solver]: "tolerance", "max_iterations"',
        ),
        ("[solver]", "[solvers]", 'unknown section or key "solvers" (did you mean "solver"?)'),
        ('title = "Hertzian steady rolling"', "friction = 0.3", "it belongs under [tangential]"),
        ("nx = 21", "nx = 21.5", "grid.nx = 21.5 (elements): must be an integer"),
        (
            "friction = 0.3",
            'friction = "high"',
            'tangential.friction = "high" (-): must be a number or a list of 2 numbers',
        ),
        (
            "creepage = [1e-3, 5e-4, 0.3]",
            "creepage = [1e-3, 5e-4]",
            "tangential.creepage = [0.001, 0.0005] (-, -, 1/m): must be a list of 3 numbers",
        ),
        (
            "load = 56e3",
            "load = 56e3\napproach = 1e-5",
            "[normal] has both of load (N) and approach (m)",
        ),
        (
            "hertz = [6e-3, 5e-3]",
            'hertz = [6e-3, 5e-3]\nfile = "g.npy"',
            "[gap] needs exactly one of hertz",
        ),
    ],
)
def test_a_case_file_refuses_what_it_does_not_know_in_one_line(tmp_path, old, new, words):
    assert old in HERTZ
    with pytest.raises(RailcorrError) as e:
        contact.load_case(_case(tmp_path, HERTZ.replace(old, new, 1)))
    assert words in str(e.value) and "\n" not in str(e.value)
    assert "['" not in str(e.value) and "None" not in str(e.value)


def test_a_misspelt_key_is_exit_2_in_one_line_and_writes_nothing(tmp_path):
    import subprocess
    import sys

    case = _case(tmp_path, HERTZ.replace("friction = 0.3", "frcition = 1"))
    r = subprocess.run(
        [sys.executable, "-m", "railcorr.cli", "contact", str(case), "-o", str(tmp_path / "o")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and r.stderr.strip().count("\n") == 0, r.stderr
    assert '"frcition"' in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o").exists()


def test_a_solve_that_does_not_converge_is_written_marked_and_exits_1_in_one_line(tmp_path):
    import subprocess
    import sys

    case = _case(tmp_path, HERTZ.replace("max_iterations = 500", "max_iterations = 2"))
    out = tmp_path / "o"
    r = subprocess.run(
        [sys.executable, "-m", "railcorr.cli", "contact", str(case), "-o", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Warning" not in r.stderr and "Traceback" not in r.stderr
    assert "did not converge in solver.max_iterations = 2" in lines[0]
    assert "marked converged = 0" in lines[0] and "NOT converged" in r.stdout
    from railcorr.results import open_results

    ds = open_results(out / "contact.nc")
    assert ds.attrs["converged"] == 0 and ds.attrs["steps_not_converged"] == 1


def test_a_transient_step_that_does_not_converge_marks_the_file(tmp_path):
    text = (ROOT / "examples" / "contact" / "corrugated_transient.toml").read_text()
    case = _case(
        tmp_path, text.replace("steps = 60", "steps = 3") + "\n[solver]\nmax_iterations = 2\n"
    )
    console = Console(record=True, width=150)
    with pytest.raises(RailcorrError, match="step 1 of 3 .and 2 more steps. did not converge"):
        contact_command(case, tmp_path / "o", console)
    from railcorr.results import open_results

    ds = open_results(tmp_path / "o" / "contact.nc")
    assert ds.attrs["converged"] == 0 and ds.attrs["steps_not_converged"] == 3


def test_the_counts_agree_with_their_nouns(tmp_path):
    # no creepage: no tangential traction, one tangential sweep
    case = _case(tmp_path, HERTZ.replace("creepage = [1e-3, 5e-4, 0.3]", "creepage = [0, 0, 0]"))
    console = Console(record=True, width=200)
    contact_command(case, tmp_path / "o", console)
    text = console.export_text()
    assert "1 tangential sweep (residual" in text, text
    assert re.search(r"\d+ normal iterations", text) and "4 figures" in text, text
