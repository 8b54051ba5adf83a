"""Benchmark of the end of an evolution run (what ``railcorr run`` does after the last passage):
gathering the passage files, writing results.nc, the figures, the report, each timed.

Run: ``python benchmarks/bench_finish.py RUN_DIR OUT_DIR`` on the directory of a finished
evolution (e.g. ``railcorr run jin2006-evolution -o RUN_DIR``); writes into OUT_DIR only.
"""

import json
import sys
import time
from pathlib import Path

from railcorr import checkpoint, plots
from railcorr.commands.run import _encoding, gather
from railcorr.evolution import ENCODING
from railcorr.report import write_report
from railcorr.results import write_netcdf
from railcorr.scenario import Scenario


def main() -> None:
    run_dir, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    ck = checkpoint.read(run_dir)
    if ck is None:
        raise SystemExit(f"{run_dir}: no checkpoint (not a railcorr run directory)")
    sc = Scenario(json.loads(ck.scenario_json), name=ck.name or "custom", preset=ck.preset or None)
    t0 = time.perf_counter()
    ds = gather(run_dir, ck, sc, interrupted=False)
    t1 = time.perf_counter()
    write_netcdf(ds, out / "results.nc", encoding=_encoding(ds, ENCODING))
    t2 = time.perf_counter()
    figs = plots.save(ds, out, ds.attrs["kind"])
    t3 = time.perf_counter()
    write_report(ds, out / "report.html", "bench_finish", figures=figs)
    t4 = time.perf_counter()
    print(
        f"{len(ck.files)} passages: gather {t1 - t0:.1f} s, write results.nc {t2 - t1:.1f} s, "
        f"figures {t3 - t2:.1f} s, report {t4 - t3:.1f} s"
    )


if __name__ == "__main__":
    main()
