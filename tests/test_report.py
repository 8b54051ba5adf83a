"""The report: `railcorr run` writes a self-contained DIR/report.html that opens in
headless Chromium (Debian's package) with no console errors and no network, with its figures and
the accelerations table (beside the paper's where the case is the paper's)."""

import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest
from railcorr.report import write_report

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"

SCENARIO = """preset = "jin2006"
[curve]
tangent_length = 0.5
[wear]
zone_start = 2.05
zone_length = 1.2
[numerics]
output_interval = 1e-4
output_interval_wear_zone = 1e-4
"""


def _need_chromium():
    if not Path(CHROMIUM).exists():
        if os.environ.get("RAILCORR_REQUIRE_CHROMIUM"):
            pytest.fail(f"{CHROMIUM} missing (install Debian's package: apt-get install chromium)")
        pytest.skip("chromium is not installed (apt-get install chromium)")


def open_in_chromium(page: Path, tmp_path: Path) -> tuple[str, list[str]]:
    """Loads `page` in headless Chromium with a fresh profile and no network services; returns
    the DOM after loading and the page's console messages (Chromium's log lines "CONSOLE")."""
    _need_chromium()
    r = subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={tmp_path / 'chromium-profile'}",
            "--enable-logging=stderr",
            "--v=0",
            "--dump-dom",
            page.resolve().as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    console = [line for line in r.stderr.splitlines() if re.search(r":CONSOLE[:(]", line)]
    return r.stdout, console


class _Dom(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.urls, self.tables, self.rows, self.ids = [], [], [], [], []
        self._row = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a.get("src", ""))
        for k in ("src", "href"):
            if k in a and not a[k].startswith(("data:", "#")):
                self.urls.append(a[k])
        if tag == "table":
            self.tables.append(a.get("class", ""))
        if tag == "tr":
            self._row = []
        if "id" in a:
            self.ids.append(a["id"])

    def handle_endtag(self, tag):
        if tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._row is not None and data.strip():
            self._row.append(data.strip())


def _parse(dom: str) -> _Dom:
    p = _Dom()
    p.feed(dom)
    return p


def test_the_console_check_sees_an_error(tmp_path):
    # The check below must be able to fail: a page that logs an error is caught.
    page = tmp_path / "bad.html"
    page.write_text(
        "<!doctype html><html><body><p>x</p>"
        "<script>console.error('railcorr-test-error')</script></body></html>"
    )
    _, console = open_in_chromium(page, tmp_path)
    assert any("railcorr-test-error" in line for line in console)


def test_railcorr_run_writes_a_report_that_opens_with_no_console_errors(tmp_path):
    _need_chromium()
    scen = tmp_path / "near.toml"
    scen.write_text(SCENARIO)
    out = tmp_path / "out"
    r = subprocess.run(
        [sys.executable, "-m", "railcorr.cli", "run", str(scen), "-o", str(out)]
        + ["--start", "1.25", "--end", "1.55"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert f"report: {out / 'report.html'}" in r.stdout
    html_text = (out / "report.html").read_text()
    dom, console = open_in_chromium(out / "report.html", tmp_path)
    assert console == [], console
    d = _parse(dom)
    assert d.urls == [], f"the report refers outside itself: {d.urls}"
    figures = [s for s in d.images if s.startswith("data:image/png;base64,")]
    assert len(figures) == len(d.images) >= 5
    assert all(len(s) > 20_000 for s in figures)
    assert "results" in d.tables and "differences" in d.tables and "provenance" in d.tables
    labels = [row[0] for row in d.rows if row]
    assert "vertical, this run" in labels and "lateral, this run" in labels
    # Not the paper's case (its own wear zone, tangent): no paper row.
    assert not any("paper" in x for x in labels)
    # What differs from the preset, the warnings (profile substitution) and the provenance.
    for key in ("curve.tangent_length", "wear.zone_start", "numerics.output_interval"):
        assert key in html_text
    assert {"warnings", "summary", "figures", "provenance"} <= set(d.ids)
    assert "Manchester contact benchmark" in html_text
    assert "railcorr run" in html_text and "--start 1.25" in html_text


def test_the_report_of_the_papers_case_sets_the_paper_beside_the_run(paper_case_passage, tmp_path):
    page = write_report(paper_case_passage, tmp_path / "report.html", "railcorr run (test)")
    dom, console = open_in_chromium(page, tmp_path)
    assert console == []
    labels = [row[0] for row in _parse(dom).rows if row]
    assert "vertical, paper (0.01 mm)" in labels and "lateral, paper (0.01 mm)" in labels
    assert "Nothing differs from the preset." in dom
