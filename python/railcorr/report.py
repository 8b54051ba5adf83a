"""The report: one self-contained HTML page per run (``DIR/report.html``) that opens anywhere
with no network — figures embedded as base64 PNG, styles inline, no script.

It holds the scenario (and what differs from the preset it starts from), the run's summary and
tables (the paper's values beside the run's where the case is the paper's), the figures, the
warnings (the engine's, loss of contact, creep saturation, the profile substitution) and the
provenance (program version, scenario, date, the command line).
"""

from __future__ import annotations

import datetime as _dt
import html
import json
import platform
import shlex
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from railcorr import _core
from railcorr.results import KINDS, kind_of
from railcorr.scenario import differences, schema, to_toml
from railcorr.summary import Summary, Table, summary_of

CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222;
       line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
tr.paper td { color: #555; font-style: italic; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #444; }
.warning { background: #fff4e0; border-left: 4px solid #e09020; padding: 0.3em 0.6em;
           margin: 0.3em 0; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.8em; }
code { font-size: 0.95em; }
p.caption { margin-bottom: 0.2em; font-weight: 600; }
"""


def _e(x) -> str:
    return html.escape(str(x), quote=True)


def _unit(key: str) -> str:
    section, _, name = key.partition(".")
    for sec in schema():
        if sec["key"] == section:
            for f in sec["fields"]:
                if f["name"] == name:
                    return "" if f["unit"] in ("", "-") else f["unit"]
    return ""


def _value(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return json.dumps(v) if isinstance(v, str) else str(v)


def _table_html(t: Table) -> str:
    head = "".join(f"<th>{_e(c)}</th>" for c in ("", *t.columns))
    rows = []
    for label, values in t.rows:
        cls = ' class="paper"' if "paper" in label else ""
        cells = "".join(f"<td>{'' if not np.isfinite(v) else f'{v:.3g}'}</td>" for v in values)
        rows.append(f"<tr{cls}><td>{_e(label)}</td>{cells}</tr>")
    return (
        f'<p class="caption">{_e(t.caption)}:</p><table class="results">'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"
    )


def _scenario_section(ds: xr.Dataset) -> str:
    if "scenario" not in ds.attrs:
        return ""
    data = json.loads(ds.attrs["scenario"])
    preset = str(ds.attrs.get("scenario_preset", "")) or "jin2006"
    name = str(ds.attrs.get("scenario_name", ""))
    diff = differences(data, preset)
    parts = [
        "<h2>Scenario</h2>",
        f"<p>Scenario <code>{_e(name)}</code>, starting from the preset <code>{_e(preset)}</code>"
        + ("" if ds.attrs.get("scenario_preset") else " (a complete file: compared with it)")
        + ".</p>",
    ]
    if diff:
        rows = "".join(
            f"<tr><td><code>{_e(k)}</code></td><td>{_e(_value(a))}</td><td>{_e(_value(b))}</td>"
            f"<td>{_e(_unit(k))}</td></tr>"
            for k, a, b in diff
        )
        parts.append(
            '<p class="caption">What differs from the preset:</p><table class="differences">'
            "<thead><tr><th>key</th><th>this run</th><th>preset</th><th>unit</th></tr></thead>"
            f"<tbody>{rows}</tbody></table>"
        )
    else:
        parts.append("<p>Nothing differs from the preset.</p>")
    parts.append(
        "<details><summary>The whole scenario (TOML)</summary>"
        f"<pre>{_e(to_toml(data, title=name))}</pre></details>"
    )
    return "\n".join(parts)


def render(
    ds: xr.Dataset,
    command: str | None = None,
    extra: Summary | None = None,
    figures=None,
) -> str:
    """The report of a results Dataset as one HTML page (a string). ``figures``: the
    ``plots.Figures`` already drawn from it (drawn here if None); ``extra``: more summary
    lines, tables or warnings (e.g. a sweep's failed points)."""
    from railcorr import plots

    kind = kind_of(ds)
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    title = KINDS[kind].title
    name = ds.attrs.get("scenario_name", "")
    summ = summary_of(ds, kind)
    if extra is not None:
        summ.lines.extend(extra.lines)
        summ.tables.extend(extra.tables)
        summ.warnings.extend(extra.warnings)
    body = [f"<h1>{_e(title)}{': ' + _e(name) if name else ''}</h1>"]
    body.append(f"<p>railcorr {_e(_core.__version__)}, {now}.</p>")
    if summ.warnings:
        body.append('<h2 id="warnings">Warnings</h2>')
        body.extend(f'<p class="warning">{_e(w)}</p>' for w in summ.warnings)
    body.append('<h2 id="summary">Summary</h2>')
    body.append("<ul>" + "".join(f"<li>{_e(x)}</li>" for x in summ.lines) + "</ul>")
    body.extend(_table_html(t) for t in summ.tables)
    figs = figures if figures is not None else plots.figures(ds)
    body.append('<h2 id="figures">Figures</h2>')
    for fname, fig in figs.drawn:
        caption = figs.captions.get(fname) or fname.replace("_", " ")
        body.append(
            f'<figure id="fig-{_e(fname)}"><img alt="{_e(fname)}" '
            f'src="data:image/png;base64,{figs.png_base64(fname, fig)}">'
            f"<figcaption>{_e(caption)}</figcaption></figure>"
        )
    for fname, why in figs.skipped:
        body.append(f"<p>Not drawn, {_e(fname.replace('_', ' '))}: {_e(why)}.</p>")
    body.append(_scenario_section(ds))
    body.append('<h2 id="provenance">Provenance</h2>')
    cmd = command if command is not None else shlex.join(sys.argv)
    prov = [
        ("program", f"railcorr {_core.__version__}"),
        ("results", title),
        ("date", now),
        ("command", cmd),
        ("python", f"{platform.python_version()} on {platform.system()} {platform.machine()}"),
    ]
    body.append(
        '<table class="provenance"><tbody>'
        + "".join(f"<tr><td>{_e(k)}</td><td><code>{_e(v)}</code></td></tr>" for k, v in prov)
        + "</tbody></table>"
    )
    if "scenario" in ds.attrs:
        body.append(
            "<details><summary>Scenario as stored in the results file (JSON)</summary>"
            f"<pre>{_e(json.dumps(json.loads(ds.attrs['scenario']), indent=1))}</pre></details>"
        )
    return (
        '<!doctype html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{_e(title)}</title><style>{CSS}</style></head>\n<body>\n"
        + "\n".join(body)
        + "\n</body></html>\n"
    )


def write_report(
    ds: xr.Dataset,
    path: str | Path,
    command: str | None = None,
    extra: Summary | None = None,
    figures=None,
) -> Path:
    """Writes the report of `ds` to `path` (e.g. DIR/report.html); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(ds, command, extra, figures), encoding="utf-8")
    return path


__all__ = ["render", "write_report"]
