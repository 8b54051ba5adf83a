"""``railcorr growth``: the growth-rate spectrum of a scenario's broadband roughness (or of its
single-wavelength corrugation): runs the seeds' passages with wear (on +R and -R, or with the
smooth-rail reference: ``method``), writes DIR/growth.nc (kind ``growth``), the figures and
DIR/report.html, prints the summary."""

from __future__ import annotations

from pathlib import Path

import xarray as xr
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from railcorr import plots
from railcorr.commands import command_line, print_figures
from railcorr.growth import growth
from railcorr.report import write_report
from railcorr.results import write_netcdf
from railcorr.summary import growth_summary


def growth_command(
    scenario: str,
    out: Path,
    console,
    seeds: list[int] | None = None,
    passages: int = 1,
    bands: tuple[float, float] | None = None,
    method: str = "antisymmetric",
    receptance: bool = True,
    start: float | None = None,
    end: float | None = None,
    workers: int | None = None,
) -> xr.Dataset:
    from railcorr.passage import check_stretch
    from railcorr.scenario import load_scenario

    sc = load_scenario(scenario)
    check_stretch(sc, start, end)  # before any run: one line naming the option and the range
    kw = {} if bands is None else {"bands": bands}
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as bar:
        tasks: dict[str, int] = {}  # one bar per run: the runs go side by side (workers)

        def progress(label: str, passage: int, fraction: float) -> None:
            if label not in tasks:
                tasks[label] = bar.add_task(label, total=1.0)
            bar.update(tasks[label], description=f"{label}, passage {passage}", completed=fraction)

        ds = growth(
            sc,
            seeds=seeds,
            passages=passages,
            method=method,
            receptance=receptance,
            start=start,
            end=end,
            progress=progress,
            workers=workers,
            **kw,
        )
    out = Path(out)
    path = write_netcdf(ds, out / "growth.nc")
    figs = plots.save(ds, out)
    report = write_report(ds, out / "report.html", command_line(), figures=figs)
    console.print(f"[bold]Growth-rate spectrum[/] ({ds.attrs.get('scenario_name', '')}): {path}")
    for line in growth_summary(ds).text():
        console.print("  " + line)
    print_figures(console, figs)
    console.print(f"  report: {report}")
    return ds
