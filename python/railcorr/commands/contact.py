"""``railcorr contact CASE.toml -o DIR``: solves one rolling-contact problem (or several
transient steps), prints the totals, writes DIR/contact.nc and its pictures. A solve that does
not converge is written marked ``converged = 0`` and then reported in one line (``NotConverged``,
exit status 1)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from railcorr import plots
from railcorr.contact import load_case, solve
from railcorr.errors import NotConverged
from railcorr.results import stamp, write_netcdf
from railcorr.words import count


def contact_command(case: Path, out: Path, console) -> xr.Dataset:
    spec = load_case(case)
    kw = spec["solve"]
    steps = spec["steps"]
    history = []
    res = None
    failed = []  # (step, result) of the solves that did not converge
    for k in range(steps):
        with warnings.catch_warnings():
            # solve() warns a library user; the command reports it itself, in one line below
            warnings.filterwarnings("ignore", "rolling contact did not converge", RuntimeWarning)
            res = solve(**kw, previous=res if (k > 0 and kw.get("rolling_step")) else None)
        if not res.converged:
            failed.append((k, res))
        history.append(
            (
                k,
                *res.force,
                res.spin_moment,
                res.stick_area,
                res.slip_area,
                res.frictional_work_total,
            )
        )
    assert res is not None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ds = res.to_dataset()
    if steps > 1:
        h = np.array(history)
        for c, (name, unit) in enumerate(
            [
                ("force_x", "N"),
                ("force_y", "N"),
                ("force_n", "N"),
                ("spin_moment", "N m"),
                ("stick_area", "m^2"),
                ("slip_area", "m^2"),
                ("frictional_work_total", "J"),
            ]
        ):
            ds[f"history_{name}"] = ("step", h[:, c + 1], {"units": unit})
    conventions = ds.attrs["conventions"]  # Kalker's axes, not the track's
    stamp(ds, None, "contact")
    ds.attrs["conventions"] = conventions
    ds.attrs["case_title"] = spec["title"]
    ds.attrs["case_file"] = Path(case).read_text()
    # converged = 1 only when every step converged (the maps are the last step's)
    ds.attrs["converged"] = int(not failed)
    ds.attrs["steps_not_converged"] = len(failed)
    nc = write_netcdf(ds, out / "contact.nc")
    figs = plots.save(ds, out)
    fx, fy, fn = res.force
    console.print(
        f"[bold]{spec['title']}[/]  ({res.mode}, {res.grid.nx} x {res.grid.ny} elements, "
        f"{steps} step{'s' if steps > 1 else ''})"
    )
    console.print(
        f"  Fx = {fx:.6g} N   Fy = {fy:.6g} N   Fn = {fn:.6g} N   Mz = {res.spin_moment:.6g} N m"
    )
    console.print(
        f"  approach = {res.approach:.6g} m   contact area = {res.contact_area:.4g} m^2 "
        f"(stick {res.stick_area:.4g}, slip {res.slip_area:.4g})"
    )
    console.print(
        f"  frictional work = {res.frictional_work_total:.6g} "
        f"{'J/m' if res.mode == 'steady' else 'J'}   max p = {np.max(res.pressure):.6g} Pa"
    )
    # the status of every step: an earlier step that did not converge taints the last one
    status = "converged" if not failed else "[bold red]NOT converged[/]"
    console.print(
        f"  {status}: {count(res.iterations_normal, 'normal iteration')} (residual "
        f"{res.residual_normal:.1e}), {count(res.iterations_tangential, 'tangential sweep')} "
        f"(residual {res.residual_tangential:.1e})"
        + (
            f", {count(res.iterations_coupling, 'normal/tangential outer iteration')} (K = "
            f"{res.inputs.get('coupling', 0.0):.4g})"
            if res.inputs.get("coupling")
            else ""
        )
    )
    console.print(f"  wrote {nc} and {count(len(figs.paths), 'figure')} in {out}")
    if failed:
        raise NotConverged(_not_converged(case, kw, steps, failed, nc))
    return ds


def _not_converged(case, kw, steps, failed, nc) -> str:
    """One line: which solve did not converge, its residuals against the tolerance, what was
    written and what to change."""
    k, r = failed[0]
    which = f"step {k + 1} of {steps}" if steps > 1 else "the solve"
    more = f" (and {count(len(failed) - 1, 'more step')})" if len(failed) > 1 else ""
    tol = kw["tolerance"]
    parts = [
        f"normal residual {r.residual_normal:.1e}",
        f"tangential residual {r.residual_tangential:.1e}",
    ]
    if kw["material"].coupling:
        parts.append(f"normal/tangential coupling residual {r.residual_coupling:.1e}")
    f = kw["friction"]
    if isinstance(f, tuple) and f[1] < f[0] and r.changes_friction:
        parts.append(f"{r.changes_friction} elements still changing stick/slip")
    return (
        f"contact case {case}: {which}{more} did not converge in solver.max_iterations = "
        f"{kw['max_iterations']} ({', '.join(parts)}; solver.tolerance = {tol:g}); "
        f"wrote {nc} marked converged = 0: raise solver.max_iterations or solver.tolerance"
    )
