"""Memory and time of gathering an evolution run's passages into its Dataset (the end of
``railcorr run`` with several passages, and of ``--resume``): ``railcorr.commands.run.gather``
on a finished run directory, in this process.

Run: ``python benchmarks/bench_gather.py DIR`` (DIR from ``railcorr run jin2006-evolution -o DIR``;
``--passages N`` gathers the first N only). Prints the Dataset's sizes, the wall time, and the
peak resident set size of the process (``resource.getrusage``: the process's own high-water mark,
imports included), next to the size of the gathered arrays (the lower bound of any gathering).
"""

from __future__ import annotations

import argparse
import json
import resource
import time
from pathlib import Path

from railcorr import checkpoint
from railcorr.commands.run import gather
from railcorr.scenario import Scenario


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--passages", type=int, default=None)
    a = ap.parse_args()
    ck = checkpoint.read(a.run_dir)
    if ck is None:
        raise SystemExit(f"{a.run_dir}: no checkpoint (not a railcorr run directory)")
    if a.passages is not None:
        ck.files = ck.files[: a.passages]
    sc = Scenario(json.loads(ck.scenario_json), name=ck.name or "custom", preset=ck.preset or None)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t = time.perf_counter()
    ds = gather(a.run_dir, ck, sc, False)
    wall = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{len(ck.files)} passages: {dict(ds.sizes)}")
    print(
        f"gather {wall:.1f} s; peak RSS {peak:.0f} MB (before the gathering {before:.0f} MB); "
        f"the gathered arrays {ds.nbytes / 2**20:.0f} MB"
    )


if __name__ == "__main__":
    main()
