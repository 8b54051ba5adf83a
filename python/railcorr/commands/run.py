"""``railcorr run``: one passage (kind ``passage``) or an evolution of N passages (kind
``evolution``) with a progress bar; writes DIR/results.nc, the figures and DIR/report.html, and
prints the summary.

A run can be stopped and continued:

- DIR/checkpoint.bin (``railcorr.checkpoint``) is written before the first passage and after
  every passage, atomically; an evolution's passages are written as DIR/passages/passage-NNNN.nc
  as each completes. A kill at any moment (``kill -9`` included) loses at most the passage in
  flight, and ``railcorr run --resume DIR`` continues from the last checkpoint, giving the
  numbers an uninterrupted run gives.
- Ctrl-C (SIGINT) or SIGTERM stops at the next consistent point (within a fraction of a second:
  the engine looks every ``PROGRESS_EVERY`` steps), writes what the run has, marked
  ``interrupted``, says how to continue, and exits with 130 (SIGINT) or 143 (SIGTERM).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import typer
import xarray as xr

from railcorr import checkpoint, plots
from railcorr.checkpoint import Checkpoint
from railcorr.commands import command_line, print_figures
from railcorr.commands.stop import StopOnSignals
from railcorr.errors import RailcorrError
from railcorr.evolution import (
    ENCODING,
    RESULTS,
    WEAR_PROGRESS_EVERY,
    encoding_of,
    gather,
    passage_file,
)
from railcorr.passage import check_run, check_stretch, crosses_wear_zone, explain
from railcorr.results import (
    clear_previous,
    open_results,
    record_files,
    report_name,
    write_netcdf,
)
from railcorr.scenario import Scenario, load_scenario
from railcorr.summary import summary_of

PROGRESS_EVERY = WEAR_PROGRESS_EVERY
"""Time steps between progress callbacks (about 30 ms of one core): how soon a signal is seen;
the wear engine's own interval, which a passage without wear takes too."""


def _done(k: int, n: int) -> str:
    """The passages done of `n`, in words: "passage 1 of 3", "passages 1–2 of 3"."""
    return f"passage 1 of {n}" if k == 1 else f"passages 1–{k} of {n}"


def _resume_hint(out: Path) -> str:
    return f"railcorr run --resume {out}"


def run_command(
    scenario: str | None,
    out: Path | None,
    passages: int | None,
    resume: Path | None,
    console,
    start: float | None = None,
    end: float | None = None,
    table: tuple[float, int, float, int] | None = None,
    wear: bool | None = None,
) -> xr.Dataset:
    """The command; returns the results Dataset. Raises RailcorrError (one line, exit status 2)
    for bad input, ``typer.Exit(130 | 143)`` when stopped by a signal. `wear`: False runs a
    single passage without its wear (None: the default, wear; on a resume, the run's own)."""
    options = {
        "start": start,
        "end": end,
        "table": None if table is None else list(table),
        "wear": wear,
    }
    if resume is not None:
        run_dir = Path(resume)
        if out is not None and Path(out).resolve() != run_dir.resolve():
            raise RailcorrError(
                f"--resume {run_dir} and -o {out}: a run is continued in its own directory; "
                "give one of them"
            )
        ck = checkpoint.read(run_dir)
        if ck is None:
            raise RailcorrError(
                f"{run_dir}: no run to resume (no {checkpoint.NAME}: the directory was not "
                "written by railcorr run, or by one older than checkpoints)"
            )
        given = None if scenario is None else load_scenario(scenario).to_json()
        checkpoint.check_resumable(ck, run_dir, given, options)
        sc = Scenario(
            json.loads(ck.scenario_json), name=ck.name or "custom", preset=ck.preset or None
        )
        n_pass = int(passages if passages is not None else ck.passages)
        if n_pass < ck.passages_done:
            raise RailcorrError(
                f"--passages = {n_pass}: the run in {run_dir} has {ck.passages_done} passages "
                "done already; give at least that many"
            )
        if (ck.kind == "passage") != (n_pass == 1):
            raise RailcorrError(
                f"--passages = {n_pass}: the run in {run_dir} is a "
                + ("single passage" if ck.kind == "passage" else "evolution")
                + "; a single passage and an evolution write different files (run the other "
                "into another directory)"
            )
        options = ck.options
        ck.passages = n_pass
    else:
        run_dir = Path(out) if out is not None else Path("out")
        sc = load_scenario(scenario if scenario is not None else "jin2006")
        n_pass = int(passages if passages is not None else sc["wear"]["passages"])
        if n_pass < 1:
            raise RailcorrError(f"--passages = {n_pass}: must be at least 1")
        if wear is False and n_pass > 1:
            raise RailcorrError(
                f"--no-wear with --passages = {n_pass}: an evolution is the wear of its passages;"
                " --no-wear is for a single passage"
            )
        options["wear"] = wear is not False
        try:
            old = checkpoint.read(run_dir)
        except RailcorrError:
            old = None
        if old is not None and old.kind == "evolution" and 0 < old.passages_done < old.passages:
            raise RailcorrError(
                f"{run_dir}: holds an unfinished run ({old.passages_done} of {old.passages} "
                f'passages of "{old.name}"); continue it with `{_resume_hint(run_dir)}`, '
                "write this run into another directory (-o), or start again there: remove "
                f"{checkpoint.path_in(run_dir)} (the files railcorr wrote there are then "
                "replaced)"
            )
        ck = Checkpoint(
            scenario_json=sc.to_json(),
            passages=n_pass,
            options=options,
            kind="passage" if n_pass == 1 else "evolution",
            name=sc.name,
            preset=sc.preset or "",
        )
    sc = sc.replace(wear={"passages": n_pass})
    tab = None if options.get("table") is None else tuple(options["table"])
    # From here on a signal is recorded, never raised: the run stops where it is consistent.
    with StopOnSignals() as stop:
        if resume is None or ck.passages_done < n_pass:
            _check_before_writing(sc, n_pass, options, tab)
        if stop.requested:
            console.print(
                f"[bold yellow]interrupted[/] by {stop.name} before the run started; nothing "
                "was written"
            )
            raise typer.Exit(stop.exit_code)
        if resume is None:
            # A new run replaces the run before it in the directory: the files that run wrote
            # (its manifest's list and its checkpoint's passage files) go, other files stay.
            clear_previous(run_dir, "run", also=[f for f, _ in old.files] if old else [])
            record_files(
                run_dir,
                "run",
                [RESULTS, checkpoint.NAME, *(["passages/passage-*.nc"] if n_pass > 1 else [])],
                replace=True,
            )
        go = _single if n_pass == 1 else _evolution
        try:
            ds = go(sc, run_dir, ck, resume is not None, console, options, tab, stop)
        except RailcorrError as e:
            raise RailcorrError(explain(sc, str(e))) from None
        if stop.requested:
            _stopped(
                console,
                stop,
                f"the run is complete in {run_dir / RESULTS}, its figures or report may not be",
                run_dir,
                f"or draw them with `railcorr plot {run_dir / RESULTS}`",
            )
    return ds


def _check_before_writing(sc: Scenario, n_pass: int, options: dict, table) -> None:
    """Everything about the run that can be checked before its first step, checked before
    anything is written (no directory, no checkpoint): the bogie's start and end on the track,
    then the engine's set-up and quasi-static start (``railcorr.passage.check_run``: profile and
    roughness files, the time step's stability limit, the output filter, the curving at the
    start), and the wear engine's where the run computes wear."""
    start, end = options.get("start"), options.get("end")
    check_stretch(sc, start, end)
    wear = bool(options.get("wear", True)) and (
        n_pass > 1 or crosses_wear_zone(sc, start, end) is None
    )
    check_run(sc, start=start, end=end, table=table, wear=wear, evolution=n_pass > 1)


def _bar(console, label: str):
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn(f"[bold]{label}[/]"),
        BarColumn(),
        TextColumn("{task.percentage:>5.1f} %  {task.fields[what]}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )


def _finish(ds: xr.Dataset, run_dir: Path, console, head: str, stop: StopOnSignals) -> xr.Dataset:
    """Figures, report, summary of a complete run (none once a stop is requested)."""
    from railcorr.report import write_report

    if stop.requested:
        return ds
    kind = ds.attrs["kind"]
    figs = plots.save(ds, run_dir, kind)
    # Beside another command's report.html (a receptance's), the run's is report-run.html.
    name = report_name(run_dir, "run")
    record_files(run_dir, "run", [p.name for p in figs.paths] + [name])
    if stop.requested:
        return ds
    report = write_report(ds, run_dir / name, command_line(), figures=figs)
    console.print(head)
    for line in summary_of(ds, kind).text():
        console.print("  " + line)
    print_figures(console, figs)
    console.print(f"  report: {report}")
    return ds


def _stopped(console, stop: StopOnSignals, what: str, run_dir: Path, again: str) -> None:
    console.print(
        f"[bold yellow]interrupted[/] by {stop.name}: {what}. Continue with "
        f"`{_resume_hint(run_dir)}` ({again})."
    )
    raise typer.Exit(stop.exit_code)


def _single(sc, run_dir, ck, resuming, console, options, table, stop) -> xr.Dataset:
    from railcorr.passage import run

    path = run_dir / RESULTS
    if resuming:
        if ck.passages_done >= 1:
            console.print(f"{path}: the passage is complete; nothing to resume")
            ds = open_results(path)
            for line in summary_of(ds, "passage").text():
                console.print("  " + line)
            return ds
        console.print(
            f"resuming {run_dir}: the passage was not complete; it runs again from its start "
            "(a single passage has no checkpoint inside it; the numbers are the same)"
        )
    checkpoint.write(run_dir, ck)
    t0 = time.time()
    with _bar(console, "passage") as bar:
        task = bar.add_task("passage", total=1.0, what="")

        def cb(frac, s):
            if stop.requested:
                return False
            bar.update(task, completed=frac, what=f"s = {s:7.2f} m")
            return True

        ds = run(
            sc,
            start=options.get("start"),
            end=options.get("end"),
            table=table,
            progress=cb,
            progress_every=PROGRESS_EVERY,
            wear=bool(options.get("wear", True)),
        )
        done = not ds.attrs["interrupted"]
        if done:
            bar.update(task, completed=1.0)
        bar.stop()
        write_netcdf(ds, path, encoding=_encoding(ds, ENCODING))
        if not done:
            s = float(ds["distance"].values[-1]) if ds.sizes.get("time", 0) else float("nan")
            _stopped(
                console,
                stop,
                f"wrote the {ds.sizes.get('time', 0)} samples to s = {s:.2f} m to {path} "
                "(attribute interrupted = 1; no figures, no report)",
                run_dir,
                "the passage runs again from its start",
            )
        ck.passages_done = 1
        ck.files = [(RESULTS, checkpoint.file_sha256(path))]
        checkpoint.write(run_dir, ck)
        if stop.requested:
            _stopped(
                console,
                stop,
                f"the passage is complete in {path}; no figures, no report",
                run_dir,
                f"or draw them with `railcorr plot {path}`",
            )
    return _finish(
        ds,
        run_dir,
        console,
        f"[bold]Passage[/] ({sc.name}): {path}  ({time.time() - t0:.1f} s)",
        stop,
    )


def _evolution(sc, run_dir, ck, resuming, console, options, table, stop) -> xr.Dataset:
    from railcorr.evolution import run_passages, start_run

    n = ck.passages
    eng, ck = start_run(
        sc,
        n,
        run_dir,
        start=options.get("start"),
        end=options.get("end"),
        table=table,
        resume=ck if resuming else False,
    )
    if resuming:
        if ck.passages_done:
            console.print(
                f"resuming {run_dir}: {_done(ck.passages_done, n)} done (checkpoint "
                f"after passage {ck.passages_done}); continuing with passage "
                f"{ck.passages_done + 1}"
                if ck.passages_done < n
                else f"resuming {run_dir}: all {n} passages done; gathering the results"
            )
        else:
            console.print(f"resuming {run_dir}: no passage was complete; starting at passage 1")
    t0 = time.time()
    with _bar(console, "evolution") as bar:
        total = bar.add_task(
            "passages", total=n, completed=ck.passages_done, what=f"{ck.passages_done}/{n} passages"
        )

        def cb(k, frac, s):
            if stop.requested:
                return False
            bar.update(total, completed=k - 1 + frac, what=f"passage {k}/{n}, s = {s:7.2f} m")
            return True

        def passage_done(k):
            bar.update(total, completed=k, what=f"{k}/{n} passages")

        ran = run_passages(
            sc,
            eng,
            ck.passages_done + 1,
            n,
            run_dir=run_dir,
            ck=ck,
            progress=cb,
            progress_every=PROGRESS_EVERY,
            go_on=lambda: not stop.requested,
            passage_done=passage_done,
        )
        bar.stop()
        complete = ck.passages_done == n
        path = run_dir / RESULTS
        if ck.passages_done:
            ds = gather(run_dir, ck, sc, interrupted=not complete)
            write_netcdf(ds, path, encoding=_encoding(ds, ENCODING))
        else:
            ds = None
        if not complete:
            k_now = ck.passages_done + 1
            held = (
                f"wrote {_done(ck.passages_done, n)} to {path} (attribute "
                "interrupted = 1; no figures, no report)"
                if ds is not None
                else f"no passage of {n} was complete: {path} not written"
            )
            if ran.stopped_at is not None:
                held += (
                    f"; passage {k_now} stopped at s = {ran.stopped_at[1]:.2f} m "
                    f"(what it ran: {run_dir / passage_file(k_now)})"
                )
            _stopped(console, stop, held, run_dir, f"passage {k_now} runs again from its start")
    return _finish(
        ds,
        run_dir,
        console,
        f"[bold]Evolution[/] ({sc.name}, {n} passages): {path}  ({time.time() - t0:.1f} s)",
        stop,
    )


_encoding = encoding_of
"""Compression of the variables with an (x, y) surface (``railcorr.evolution.encoding_of``)."""
