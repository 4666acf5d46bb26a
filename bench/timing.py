"""The benchmarks' one way to time a whole process: wall time around it by
perf_counter (a shell's `date` costs more than a small batch), peak memory
and CPU time by wait4."""
import os
import statistics
import subprocess
import time


def run(argv, reps):
    """Runs argv reps times; returns (median wall seconds, peak RSS kB), the
    median None when a run exited non-zero."""
    ts, rss = [], 0
    for _ in range(reps):
        t0 = time.perf_counter()
        p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, ru = os.wait4(p.pid, 0)
        ts.append(time.perf_counter() - t0)
        rss = max(rss, ru.ru_maxrss)
        if os.waitstatus_to_exitcode(status) != 0:
            return None, rss
    return statistics.median(ts), rss
