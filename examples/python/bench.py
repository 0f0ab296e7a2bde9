"""The Python package's overhead on the ROAMeR's constraints, measured in one run:
`Robot.constraints` per call above the same Rust work timed inside the module (target
≤ 2 µs), and `Robot.constraints_batch` of 10⁵ configurations per configuration against the
Rust batch (target ≤ 1.5×). Best of several repeats (a shared machine is noisy).

    python examples/python/bench.py [--n 100000] [--calls 20000]
"""

import argparse
import time
from pathlib import Path

import numpy as np

import awr

REPO = Path(__file__).resolve().parents[2]


def best(f, repeats=7):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--calls", type=int, default=20_000)
    args = parser.parse_args()
    robot = awr.load(REPO / "robots" / "roamer.yaml")
    q = np.full(len(robot.joints), 0.3)

    def calls():
        for _ in range(args.calls):
            robot.constraints(q)

    py_call = best(calls) / args.calls
    rust_call = min(robot._rust_constraints_seconds(list(q), args.calls) for _ in range(7))
    qs = np.random.default_rng(0).uniform(-1.5, 1.5, size=(args.n, len(robot.joints)))
    py_batch = best(lambda: robot.constraints_batch(qs), 5)
    rust_batch = min(robot._rust_batch_seconds(qs) for _ in range(5))
    print(f"constraints: Python {py_call * 1e6:.3f} µs/call, Rust {rust_call * 1e6:.3f} µs/call, "
          f"overhead {(py_call - rust_call) * 1e6:.3f} µs (target ≤ 2 µs)")
    print(f"constraints_batch of {args.n}: Python {py_batch / args.n * 1e9:.1f} ns/config, "
          f"Rust {rust_batch / args.n * 1e9:.1f} ns/config, ratio {py_batch / rust_batch:.3f} "
          f"(target ≤ 1.5)")


if __name__ == "__main__":
    main()
