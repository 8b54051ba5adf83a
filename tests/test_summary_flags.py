"""What a passage's and an evolution's summary say beside their numbers: the normal load's peaks
leave out the start's settling length (and say so), every Table-3 value outside 0.5-2 times the
paper's is flagged with a pointer to docs/validation.md, and an evolution whose surface does not
change says why (on the bitwise cases: tests/bitwise_cases.py)."""

import json
import re

import bitwise_cases
import numpy as np
import pytest
from railcorr import paper, summary
from railcorr.summary import evolution_summary, passage_summary


@pytest.fixture(scope="module")
def passage():
    return bitwise_cases.passage()["passage"]


def _line(text, start):
    return next(line for line in text if line.startswith(start))


def test_the_peaks_of_the_normal_load_leave_out_the_start_settling(passage):
    ds = passage
    spacing = json.loads(ds.attrs["scenario"])["sleeper"]["spacing"]
    s = np.asarray(ds["distance"])
    keep = s >= s[0] + 2 * spacing
    line = _line(passage_summary(ds).text(), "normal load over the run")
    assert "after the run's first 1.2 m (2 sleeper spans, for the start to settle)" in line
    got = [float(v) for v in re.findall(r"(-?[0-9.]+)/(-?[0-9.]+)", line) for v in v]
    want = []
    for w in (1, 2, 3, 4):
        v = np.asarray(ds["normal_load"].sel(wheel=w))[keep] / 1e3
        want += [v.min(), v.max()]
    np.testing.assert_allclose(got, want, atol=0.051)
    # the whole run's maximum of wheel 1 (in the first 1.2 m) is not the one printed
    assert float(ds["normal_load"].sel(wheel=1).max()) / 1e3 > got[1] + 0.3


def test_table3_values_outside_half_to_twice_the_papers_are_flagged(passage, monkeypatch):
    # the bitwise passage is not the paper's case: set its Table-3 row beside it as if it were
    monkeypatch.setattr(paper, "table3_depth", lambda sc: 0.01e-3)
    s = passage_summary(passage)
    t = next(t for t in s.tables if t.caption.startswith("peak-to-trough accelerations"))
    rows = dict(t.rows)
    want = []
    for k in ("vertical", "lateral"):
        for c, a, b in zip(
            t.columns, rows[f"{k}, this run"], rows[f"{k}, paper (0.01 mm)"], strict=True
        ):
            if np.isfinite(a) and np.isfinite(b) and not 0.5 <= a / b <= 2.0:
                want.append(f"{k} {c} {a / b:.2g}x")
    assert want  # the short zone in the transition is far from the paper's values
    flag = [w for w in s.warnings if w.startswith("Table 3:")]
    assert len(flag) == 1
    assert f"{len(want)} values outside 0.5-2 times the paper's" in flag[0]
    assert ", ".join(want) in flag[0] and "docs/validation.md" in flag[0]


def test_the_likely_misprint_of_table3_is_named_beside_the_02_micron_case(passage, monkeypatch):
    # Table 3's Bal-R at 0.002 mm (0.229 g) is ten times what every other column's growth with
    # the depth gives (0.0229 g): the summary of that case says so
    per_mm = {d: [v / (d * 1e3) for v in paper.TABLE3[d]["vertical"][7:]] for d in paper.TABLE3}
    likely, _ = paper.TABLE3_MISPRINTS[(0.002e-3, "vertical", "Bal-R")]
    assert per_mm[0.002e-3][1] > 8 * per_mm[0.01e-3][1]  # the printed value, 10 x off
    assert 0.9 < likely / (0.002 * per_mm[0.01e-3][1]) < 1.15  # the likely one, in line
    monkeypatch.setattr(paper, "table3_depth", lambda sc: 0.002e-3)
    text = passage_summary(passage).text()
    line = _line(text, "Table 3, vertical Bal-R:")
    assert "likely a misprint of 0.0229 g" in line and line.endswith("read against 0.0229 g")
    monkeypatch.setattr(paper, "table3_depth", lambda sc: 0.01e-3)
    assert not [x for x in passage_summary(passage).text() if x.startswith("Table 3, vertical")]


def test_a_leading_to_trailing_ratio_far_from_the_papers_is_flagged(passage, monkeypatch):
    # the bitwise passage's ratios (about 3 and 1.1) set beside a paper's value as if its case
    monkeypatch.setattr(paper, "wear_case", lambda sc: True)
    line = _line(passage_summary(passage).text(), "undulatory wear of the leading over")
    hi, lo = (float(v) for v in re.findall(r"wheel \d / wheel \d ([0-9.e+-]+)", line))
    assert hi / lo > 2.5

    def flags(reference):
        monkeypatch.setattr(paper, "LEADING_TO_TRAILING_WAVE", reference)
        s = passage_summary(passage)
        return [w for w in s.warnings if w.startswith("undulatory wear of the leading")]

    assert not flags((hi * lo) ** 0.5)  # both within 0.5-2 times
    (flag,) = flags(hi)  # the low rail's 2.5 times below
    assert f"outside 0.5-2 times the paper's about {hi:g} (Fig. 16)" in flag
    assert "docs/validation.md" in flag


def test_no_flag_without_the_papers_row(passage):
    assert not [w for w in passage_summary(passage).warnings if w.startswith("Table 3:")]
    assert summary.BAND == (0.5, 2.0)


def test_an_evolution_without_evolution_says_why():
    evo = bitwise_cases.evolution()["evolution"]
    text = evolution_summary(evo).text()
    line = _line(text, "no visible evolution:")
    assert "the 2 passages wore at most 0.0244 nm of undulatory depth (wheel 1)" in line
    assert "4.99 µm peak to trough" in line and "wear.coefficient = 1e-09" in line
    assert '"Evolution over passages"' in line and "studies/evolution_scaled.toml" in line
    # scaled so that the wear is a tenth of the initial irregularity: an evolution, no such line
    big = evo.copy()
    big["wear_depth"] = evo["wear_depth"] * 1e5
    assert not [x for x in evolution_summary(big).text() if x.startswith("no visible evolution")]
