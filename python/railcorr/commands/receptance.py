"""``railcorr receptance``: computes the track receptance and natural frequencies, writes
DIR/receptance.nc, the figures and DIR/report.html, prints the resonances."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from railcorr import plots
from railcorr.commands import command_line, print_figures
from railcorr.receptance import receptance
from railcorr.report import write_report
from railcorr.results import clear_previous, record_files, report_name, write_netcdf
from railcorr.scenario import load_scenario
from railcorr.summary import receptance_summary


def receptance_command(scenario: str, out: Path, console) -> xr.Dataset:
    """The command. In `out` it replaces what an earlier receptance wrote there (the files its
    manifest lists, ``railcorr.results.clear_previous``), never another command's: beside a
    run's report.html its report is report-receptance.html (``railcorr.results.report_name``)."""
    sc = load_scenario(scenario)
    out = Path(out)
    rc = sc["receptance"]
    with console.status(
        f"receptance of {rc['spans']} spans, modes {rc['modes_vertical']}/{rc['modes_lateral']}/"
        f"{rc['modes_torsion']} (vertical/lateral/torsion), "
        f"{rc['frequency_min']:g}–{rc['frequency_max']:g} Hz"
    ):
        ds = receptance(sc)
    clear_previous(out, "receptance")
    record_files(out, "receptance", ["receptance.nc"])
    path = write_netcdf(ds, out / "receptance.nc")
    figs = plots.save(ds, out)
    name = report_name(out, "receptance")
    record_files(out, "receptance", [p.name for p in figs.paths] + [name])
    report = write_report(ds, out / name, command_line(), figures=figs)
    console.print(f"[bold]Track receptance[/] ({sc.name}): {path}")
    for line in receptance_summary(ds).text():
        console.print("  " + line)
    print_figures(console, figs)
    console.print(f"  report: {report}")
    return ds
