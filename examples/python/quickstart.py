"""awr from Python in a page: load the ROAMeR, its constraint matrices P and Q at a
configuration, the analysis, a simulation of its default scenario, and a matplotlib figure
of the paths (written as a PNG with the Agg backend, so no display is needed).

    python examples/python/quickstart.py [--out DIR]    # writes DIR/quickstart.png
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import awr  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO / "out" / "python")
    args = parser.parse_args()

    robot = awr.load(REPO / "robots" / "roamer.yaml")
    print(f"{robot.name}: {len(robot.wheels)} wheels, joints {', '.join(robot.joints)}")

    # P V_B = Q q̇ at a configuration named joint by joint (the others at 0).
    q = {name: 0.3 for name in robot.joints if "hip" in name or "steer" in name}
    p, qm = robot.constraints(q)
    print(f"P {p.shape} (rows × {robot.body_axes}), Q {qm.shape}")
    print(np.array2string(p, precision=3, suppress_small=True))

    analysis = robot.analyze()
    print("analysis:", ", ".join(sorted(analysis)))

    result = awr.simulate(robot)
    print(f"scenario `{result.scenario}` ({result.model} model):")
    for run in result.runs:
        print(f"  {run.family:<8} path RMS {run.summary['path_rms_m'] * 1e3:.3f} mm")

    fig, ax = plt.subplots(figsize=(6, 6))
    first = result.runs[0]
    ax.plot(first["x_ref"], first["y_ref"], "k--", label="reference")
    for run in result.runs:
        ax.plot(run["x"], run["y"], label=run.family)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{robot.name} on `{result.scenario}`")
    ax.legend()
    args.out.mkdir(parents=True, exist_ok=True)
    png = args.out / "quickstart.png"
    fig.savefig(png, dpi=100)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
