"""``railcorr sweep SWEEP.toml``: runs the points on Dask with one progress bar over them,
writes each point as it finishes (DIR/points/), then DIR/sweep.nc, its figures and
DIR/report.html, and prints what was swept and what failed."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from railcorr import plots
from railcorr.commands import command_line, print_figures
from railcorr.report import write_report
from railcorr.summary import sweep_summary
from railcorr.sweep import check_cluster, load_sweep, sweep
from railcorr.words import count


def sweep_command(
    path: Path, out: Path, scheduler: str | None, workers: int | None, console
) -> xr.Dataset:
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    check_cluster(scheduler, workers)
    sw = load_sweep(path)  # a bad file stops here, before a cluster starts
    out = Path(out)
    where = f"the Dask scheduler at {scheduler}" if scheduler else "a local Dask cluster"
    n = len(sw.points)
    console.print(
        f"[bold]Sweep[/] of {count(n, f'{sw.kind.name} point')} over "
        f"{', '.join(sw.keys)} on {where}"
    )
    with Progress(
        TextColumn("[bold]points[/]"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
    ) as bar:
        task = bar.add_task("points", total=len(sw.points))

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        ds = sweep(sw, out, scheduler=scheduler, workers=workers, progress=progress)
    skipped = len(sw.points) - int(ds.attrs["points_run"])
    if skipped:
        done = f"{skipped} point was" if skipped == 1 else f"{skipped} points were"
        console.print(f"  {done} already done in {out / 'points'}: not run again")
    figs = plots.save(ds, out)
    report = write_report(ds, out / "report.html", command_line(), figures=figs)
    console.print(f"  {out / 'sweep.nc'}")
    for line in sweep_summary(ds).text():
        console.print("  " + line)
    print_figures(console, figs)
    console.print(f"  report: {report}")
    return ds
