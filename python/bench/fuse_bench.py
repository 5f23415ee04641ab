#!/usr/bin/env python3
"""Samples per second of imud.fuse on a recording, against the C++ loop alone.

  PYTHONPATH=build/python python3 python/bench/fuse_bench.py TRIAL.imu.csv [--min-samples 100000]

imud.fuse is timed from numpy arrays in to the FuseResult out (argument checks, the tracker, the
output arrays). The C++ loop is the same tracker over the same rows prepared as ImuSamples in C++
beforehand, keeping each orientation, timed in C++. Both count the CPU time of the calling thread
(time.thread_time, CLOCK_THREAD_CPUTIME_ID), not wall time, which on a shared machine includes the
waits for a core; the two alternate, --repeat runs each, and the best of each is reported. A trial
shorter than --min-samples rows is repeated end to end (time shifted on) until it is that long.
Use an optimized build (RelWithDebInfo or Release) for numbers.
"""

import argparse
import sys
import time

import numpy as np

import imud
from imud import _imud


def tile(d, min_samples):
    """The recording repeated until it has min_samples rows, each copy after the previous one."""
    n = len(d["gyr"])
    copies = max(1, -(-min_samples // n))
    t = d["timestamps_ns"]
    step = int(np.median(np.diff(t)))
    span = int(t[-1] - t[0]) + step
    out = {"timestamps_ns": np.concatenate([t + k * span for k in range(copies)])}
    for key in ("gyr", "acc", "mag"):
        out[key] = None if d[key] is None else np.concatenate([d[key]] * copies)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("trial", help="an IMU CSV file, e.g. <build>/broad/07_undisturbed_fast_rotation_B.imu.csv")
    parser.add_argument("--min-samples", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=10)
    parser.add_argument("--filter", default="layered", choices=imud.filter_names())
    args = parser.parse_args()

    d = tile(imud.read_euroc(args.trial), args.min_samples)
    n = len(d["gyr"])
    args_in = (d["gyr"], d["acc"], d["mag"])

    def python_fuse():
        t0 = time.thread_time()
        imud.fuse(*args_in, timestamps_ns=d["timestamps_ns"], filter=args.filter)
        return time.thread_time() - t0

    def cxx_loop():
        return _imud.tracker_loop_seconds(*args_in, d["timestamps_ns"], None, args.filter, {})

    runs = [(python_fuse(), cxx_loop()) for _ in range(args.repeat)]
    py_s = min(r[0] for r in runs)
    cxx_s = min(r[1] for r in runs)
    print(f"{args.trial}: {n} samples, filter {args.filter}, CPU time, best of {args.repeat}")
    print(f"imud.fuse      {py_s:.4f} s  {n / py_s:,.0f} samples/s")
    print(f"C++ loop       {cxx_s:.4f} s  {n / cxx_s:,.0f} samples/s")
    print(f"overhead       {100 * (py_s / cxx_s - 1):+.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
