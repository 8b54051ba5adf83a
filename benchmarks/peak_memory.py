"""Peak memory of a command and all the processes it starts (e.g. a sweep's Dask workers).

``/usr/bin/time -v`` reports the largest single process only; this samples the whole process
tree every 50 ms and prints the peak of the summed resident set sizes (RSS, MB) and of the
largest single process, beside the command's wall time. Shared pages count in every process
that maps them, so the sum is an upper bound.

Run: ``python benchmarks/peak_memory.py railcorr receptance -o out-receptance``.
"""

import subprocess
import sys
import time

import psutil


def tree_rss(root: psutil.Process) -> tuple[int, int]:
    procs = [root]
    try:
        procs += root.children(recursive=True)
    except psutil.NoSuchProcess:
        pass
    total = largest = 0
    for p in procs:
        try:
            rss = p.memory_info().rss
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        total += rss
        largest = max(largest, rss)
    return total, largest


def main() -> int:
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    t0 = time.perf_counter()
    proc = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
    root = psutil.Process(proc.pid)
    peak_total = peak_one = 0
    while proc.poll() is None:
        total, one = tree_rss(root)
        peak_total, peak_one = max(peak_total, total), max(peak_one, one)
        time.sleep(0.05)
    wall = time.perf_counter() - t0
    print(
        f"{' '.join(sys.argv[1:])}: exit {proc.returncode}, {wall:.1f} s, peak RSS of the "
        f"process tree {peak_total / 1e6:.0f} MB (largest process {peak_one / 1e6:.0f} MB)"
    )
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
