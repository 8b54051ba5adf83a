"""Tables generated from the engine's declarations must stay equal to the docs that carry them:
the parameter table of docs/model.md (the scenario schema), the variables of a passage and of
an evolution's wear in docs/user-guide.md (the engine's output declarations)."""

from pathlib import Path

from railcorr.docs import parameter_table, variables_table, wear_variables_table

MODEL = Path(__file__).parents[1] / "docs" / "model.md"
GUIDE = Path(__file__).parents[1] / "docs" / "user-guide.md"


def test_parameter_table_in_model_md_is_current():
    text = MODEL.read_text()
    begin, end = "<!-- parameters:begin -->\n", "<!-- parameters:end -->"
    assert begin in text and end in text
    table = text.split(begin, 1)[1].split(end, 1)[0]
    assert table == parameter_table(), "run: python -m railcorr.docs, paste into docs/model.md"


def test_variables_table_in_the_user_guide_is_current():
    text = GUIDE.read_text()
    begin, end = "<!-- variables:begin -->\n", "<!-- variables:end -->"
    assert begin in text and end in text
    table = text.split(begin, 1)[1].split(end, 1)[0]
    hint = "run: python -m railcorr.docs variables, paste into docs/user-guide.md"
    assert table == variables_table(), hint


def test_wear_variables_table_in_the_user_guide_is_current():
    text = GUIDE.read_text()
    begin, end = "<!-- evolution-variables:begin -->\n", "<!-- evolution-variables:end -->"
    assert begin in text and end in text
    table = text.split(begin, 1)[1].split(end, 1)[0]
    hint = "run: python -m railcorr.docs wear-variables, paste into docs/user-guide.md"
    assert table == wear_variables_table(), hint


def test_every_variable_of_an_evolution_is_in_the_user_guide():
    from railcorr.evolution import PER_PASSAGE

    text = GUIDE.read_text()
    at = text.index("<!-- evolution-variables:begin -->")
    block = text[at : text.index("## railcorr plot", at)]
    for v in (*PER_PASSAGE, "wheelset_distance", "rail_initial_depth"):
        assert f"`{v}`" in block, v


def test_the_readme_wear_zone_run_computes_wear():
    """Every `--start S --end E` that the README and the user guide give for a run through the
    wear zone lets every wheel cross the whole wear zone of the default preset."""
    import re

    from railcorr.passage import crosses_wear_zone
    from railcorr.scenario import load_scenario

    sc = load_scenario("jin2006")
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    found = 0
    for text in (readme, GUIDE.read_text()):
        for s, e in re.findall(r"--start ([\d.]+) --end ([\d.]+)\S*[^\n]*wear zone", text):
            found += 1
            assert crosses_wear_zone(sc, float(s), float(e)) is None, (s, e)
    assert found >= 2
