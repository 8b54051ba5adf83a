"""Bitwise fingerprints of five short runs (tests/bitwise_cases.py): the engine's and the
package's layout may change, their numbers may not. Each case is compared variable by variable
with the fingerprint recorded in tests/data/bitwise/; a variable that moved is named with its
recorded and its new maximum absolute value. An intended change of the physics records them
again (`python tests/bitwise_cases.py record`) in the same commit, which says why."""

import json

import bitwise_cases
import pytest

# the growth spectrum (~8 s) and the exact creep table (built on first use in a fresh cache, 1-4
# min) are slow; the other three run in a few seconds
SLOW = {"creep_models", "growth"}


@pytest.mark.parametrize(
    "case",
    [
        pytest.param(c, marks=pytest.mark.slow) if c in SLOW else c
        for c in sorted(bitwise_cases.CASES)
    ],
)
def test_bitwise_the_same_as_recorded(case):
    recorded = json.loads((bitwise_cases.DATA / f"{case}.json").read_text())
    now = {k: bitwise_cases.fingerprint(ds) for k, ds in bitwise_cases.CASES[case]().items()}
    assert sorted(now) == sorted(recorded)
    moved = []
    for run, fp in now.items():
        want = recorded[run]
        assert sorted(fp["variables"]) == sorted(want["variables"]), f"{run}: variables differ"
        for name, v in fp["variables"].items():
            w = want["variables"][name]
            if v != w:
                moved.append(
                    f"{run}.{name}: {w.get('dtype')} {w.get('shape')} max |.| "
                    f"{w.get('max_abs')} -> {v.get('dtype')} {v.get('shape')} {v.get('max_abs')}"
                )
        for k in sorted(set(fp["attrs"]) | set(want["attrs"])):
            if fp["attrs"].get(k) != want["attrs"].get(k):
                moved.append(f"{run} attribute {k}: {want['attrs'].get(k)} -> {fp['attrs'].get(k)}")
    assert not moved, "not bitwise the same:\n" + "\n".join(moved)
