"""Input of ``railcorr run`` checked before the first step: file paths in a scenario file read
from its own directory, values the engine would refuse only once running, the run's options
against the track, and what a run leaves in its output directory."""

from __future__ import annotations

import json

import numpy as np
from railcorr import _core
from railcorr.scenario import BUILTIN_PROFILES, PATH_KEYS, load_scenario, schema

ROUGH = "# s m, depth m\n10.0 0.0\n10.5 2e-6\n11.0 -1e-6\n"


def _case(tmp_path, body: str, name: str = "sc.toml"):
    case = tmp_path / "case"
    case.mkdir(exist_ok=True)
    (case / name).write_text('preset = "jin2006"\n' + body)
    return case / name


def test_relative_paths_in_a_scenario_file_are_read_from_its_directory(tmp_path, monkeypatch):
    f = _case(
        tmp_path,
        '[corrugation]\nkind = "none"\n[roughness]\nkind = "file"\nfile_high = "rough.txt"\n'
        '[rail]\nrail_profile = "uic60"\n',
    )
    (f.parent / "rough.txt").write_text(ROUGH)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    sc = load_scenario("../case/sc.toml")
    assert sc["roughness"]["file_high"] == str(f.parent / "rough.txt")
    # A built-in profile name stays a name; "" stays no file.
    assert sc["rail"]["rail_profile"] == "uic60" and sc["roughness"]["file_low"] == ""
    assert sc["vehicle"]["wheel_profile"] == "S1002"
    # The engine reads the file from there (the scenario as stored in a results file, too).
    d = _core.initial_depth(sc.to_json(), 0, np.array([10.25]), np.array([0.0]))
    assert abs(float(d[0, 0]) - 1e-6) < 1e-15
    again = load_scenario(json.loads(sc.to_json()))
    assert again["roughness"]["file_high"] == str(f.parent / "rough.txt")


def test_every_text_key_of_the_schema_is_a_path_or_a_choice():
    # A new text-valued key is either listed as path-valued or a choice among words.
    for sec in schema():
        for fld in sec["fields"]:
            if isinstance(fld["default"], str) and (sec["key"], fld["name"]) not in PATH_KEYS:
                assert fld["allowed"].startswith("must be one of"), (sec["key"], fld["name"])


def test_the_built_in_profile_names_are_the_engines():
    for name in BUILTIN_PROFILES:
        kind = "rail" if name in ("UIC60", "CHN60") else "wheel"
        assert _core.geometry_profile(name, kind, np.zeros(0))["name"]
