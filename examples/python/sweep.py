"""A friction × payload sweep of the paper run on the rapier plant: every point run
serially, then again on a Dask cluster (a `LocalCluster` of two worker processes here;
pass `--scheduler ADDRESS` to use a real one), and the two sets of results asserted
identical — the same code runs, so they agree to the last bit.

    python examples/python/sweep.py [--mu 0.6 1.0] [--payload 0 2] [--scheduler ADDRESS]
"""

import argparse
import itertools
from pathlib import Path

import awr

REPO = Path(__file__).resolve().parents[2]
ROBOT = str(REPO / "robots" / "roamer.yaml")
SCENARIO = str(REPO / "scenarios" / "paper-circle.yaml")


def run_point(mu: float, payload: float) -> dict:
    """One point: the paper run (its two schemes) on rapier at friction `mu` and extra
    chassis mass `payload` (kg). A worker loads the robot itself (a Robot stays in its
    process); the summary dict travels back."""
    robot = awr.load(ROBOT)
    result = awr.simulate(
        robot,
        SCENARIO,
        plant="rapier",
        families=["scheme1", "scheme2"],
        mu=mu,
        payload=payload,
    )
    return result.summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mu", type=float, nargs="+", default=[0.6, 1.0])
    parser.add_argument("--payload", type=float, nargs="+", default=[0.0, 2.0])
    parser.add_argument("--scheduler", help="a Dask scheduler's address (default: a local cluster)")
    args = parser.parse_args()
    points = list(itertools.product(args.mu, args.payload))

    serial = [run_point(mu, payload) for mu, payload in points]

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True)
        client = Client(cluster)
    try:
        futures = client.map(run_point, *zip(*points), pure=False)
        parallel = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    assert parallel == serial, "the Dask results differ from the serial ones"
    print(f"{'mu':>5} {'payload':>8} {'family':<8} {'path RMS':>12} {'slip max':>12}")
    for (mu, payload), summary in zip(points, serial):
        for family in ("scheme1", "scheme2"):
            s = summary[family]
            print(
                f"{mu:>5} {payload:>8} {family:<8} {s['path_rms_m'] * 1e3:>9.4f} mm "
                f"{s['slip_max_after_transient']:>8.2e} m/s"
            )
    print(f"{len(points)} points: serial and Dask (2 workers) results identical")


if __name__ == "__main__":
    main()
