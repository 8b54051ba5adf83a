"""The summary compares with the paper only where the case is the paper's, in railcorr's signs
(a 60 km/h run must not print the paper's 80 km/h rows, nor its "f_B ~ 740 Hz")."""

import railcorr
from railcorr import paper
from railcorr.summary import passage_summary


def test_which_cases_are_the_papers():
    sc = railcorr.load_scenario("jin2006")
    assert paper.table3_depth(sc) == 0.01e-3 and paper.curving_case(sc) == []
    # Numerics (time step, output rate, modes, receptance grid) do not change the case.
    fine = sc.replace(numerics={"time_step": 2e-6}, track_model={"modes_vertical": 120})
    assert paper.table3_depth(fine) == 0.01e-3 and paper.curving_case(fine) == []
    # The other Table 3 depths; a depth the paper did not run is not a Table 3 row.
    assert paper.table3_depth(sc.replace(corrugation={"depth": 0.05e-3})) == 0.05e-3
    assert paper.table3_depth(sc.replace(corrugation={"depth": 0.02e-3})) is None
    # Another speed, wavelength, track or excitation is not the paper's case.
    slow = sc.replace(operation={"speed": 60 / 3.6})
    assert paper.table3_depth(slow) is None and paper.curving_case(slow) == ["operation.speed"]
    assert paper.table3_depth(sc.replace(corrugation={"wavelength": 0.08})) is None
    assert paper.curving_case(sc.replace(corrugation={"wavelength": 0.08})) == []
    assert paper.table3_depth(sc.replace(dent={"kind": "vertical"})) is None
    assert paper.curving_case(sc.replace(pad={"stiffness_vertical": 1.2e8})) == [
        "pad.stiffness_vertical"
    ]


def test_the_papers_case_is_set_beside_the_paper_in_railcorrs_signs(paper_case_passage):
    s = passage_summary(paper_case_passage)
    text = "\n".join(s.text())
    rows = [label for t in s.tables for label, _ in t.rows]
    assert rows == [
        "vertical, this run",
        "vertical, paper (0.01 mm)",
        "lateral, this run",
        "lateral, paper (0.01 mm)",
    ]
    assert "paper f_A ≈ 40 Hz, f_B ≈ 740 Hz" in text
    # Steady curving: the paper's values in railcorr's signs, and how the paper writes them.
    assert "paper -10/-4.7 mm, -0.31/+0.076 deg" in text
    assert "the paper writes shifts 10 / 4.7 mm and yaws 0.31 / -0.076 deg" in text
    assert "corrugation passing v/λ = 741 Hz" in text


def test_another_speed_is_not_set_beside_the_paper(tmp_path):
    from conftest import SMALL_TABLE, near_wear_zone

    ds = railcorr.run(
        near_wear_zone(operation={"speed": 60 / 3.6}), start=1.25, end=1.55, table=SMALL_TABLE
    )
    s = passage_summary(ds)
    # (The warnings name the paper's profiles, which stand in for its LM wheel: not compared.)
    text = "\n".join(s.lines + [t.caption for t in s.tables])
    assert "paper" not in text and "f_B" not in text and "740" not in text
    assert "corrugation passing v/λ = 556 Hz" in text
    assert "sleeper passing v/l_s = 28 Hz" in text
    assert [label for t in s.tables for label, _ in t.rows] == [
        "vertical, this run",
        "lateral, this run",
    ]


def test_every_summary_is_of_a_kind_of_results():
    from railcorr.results import KINDS
    from railcorr.summary import SUMMARIES

    assert set(SUMMARIES) <= set(KINDS)
