"""The deployment runtime from Python: the drive layer and the odometry, checked against the
bare controller step, the drive layer's own limits, and the CLI's `awr odometry` replay."""

import numpy as np
import pytest

import awr
from test_awr import at_repo, cli  # noqa: F401 (the autouse fixture: run at the repository)

DT = 0.01


def test_a_drive_layer_without_limits_is_the_controller_step():
    for path, family in [("robots/diffdrive.urdf", "inverse"), ("robots/swerve.yaml", "steered")]:
        robot = awr.load(path)
        layer = robot.drive_layer(family)
        controller = robot.controller(family)
        q = np.linspace(0.1, 0.4, len(robot.joints))
        xdot = np.array([0.3, 0.1, 0.2]) if family == "steered" else np.array([0.3, 0.0, 0.2])
        layer.command(0.0, xdot)
        rates, report = layer.step(0.0, q, k_steer=5.0)
        want, _ = controller.step(q, xdot, k_steer=5.0)
        assert np.array_equal(rates, want), (path, rates, want)
        assert not report["stale"] and not report["twist_limited"]
        assert np.array_equal(report["twist"], xdot)
        assert np.array_equal(layer.rates, rates)


def test_a_stale_command_ramps_to_rest_within_the_deceleration():
    robot = awr.load("robots/diffdrive.urdf")
    limits = {"vx": {"acceleration": 1.0, "deceleration": 0.5}, "timeout": 0.1}
    layer = robot.drive_layer("inverse", limits=limits)
    q = np.zeros(len(robot.joints))
    vx, stale_from = [], None
    for k in range(200):
        t = k * DT
        if t <= 1.0:
            layer.command(t, np.array([0.3, 0.0, 0.0]))
        rates, report = layer.step(t, q)
        vx.append(report["twist"][0])
        if report["stale"] and stale_from is None:
            stale_from = t
    vx = np.array(vx)
    # Up at 1 m/s² (0.3 s), held, stale once the last command (t = 1.0) is 0.1 s old.
    assert np.all(np.diff(vx[:40]) <= 1.0 * DT + 1e-12)
    assert vx[50] == pytest.approx(0.3)
    assert 1.09 < stale_from < 1.12
    falling = np.diff(vx[111:])
    assert np.all(falling >= -0.5 * DT - 1e-12) and falling.min() < -0.5 * DT + 1e-9
    # 0.3 m/s at 0.5 m/s² is 0.6 s: at rest by 1.71 s, and the wheels with it.
    assert vx[-1] == 0.0 and np.all(rates == 0.0)


def test_drive_limits_are_checked_as_a_scenarios_drive_section():
    robot = awr.load("robots/diffdrive.urdf")
    with pytest.raises(awr.UsageError, match="drive.vx"):
        robot.drive_layer("inverse", limits={"vx": {"deceleration": -1.0}})
    with pytest.raises(awr.UsageError, match="unknown field"):
        robot.drive_layer("inverse", limits={"vz": {"velocity": 1.0}})
    with pytest.raises(awr.UsageError, match="command_until"):
        robot.drive_layer("inverse", limits={"command_until": 2.0})
    with pytest.raises(awr.LoadError, match="steered"):
        robot.drive_layer("steered")


def swerve_log(tmp_path, slip):
    """A log of the swerve base's joints driven along a constant twist by the steered
    family (logged once the wheels are aligned), the first wheel spinning `slip` rad/s too
    fast from 0.3 to 0.5 s; written as CSV (every value printed so it reads back exactly)
    and returned as (robot, path, t, q)."""
    robot = awr.load("robots/swerve.yaml")
    controller = robot.controller("steered")
    wheel = robot.joints.index(robot.wheels[0])
    q = np.zeros(len(robot.joints))
    xdot = np.array([0.2, 0.05, 0.3])
    for _ in range(100):
        rates, _ = controller.step(q, xdot)
        q = q + rates * DT
    ts, qs = [], []
    for k in range(81):
        t = k * DT
        ts.append(t)
        qs.append(q.copy())
        rates, _ = controller.step(q, xdot)
        if 0.3 <= t < 0.5:
            rates[wheel] += slip
        q = q + rates * DT
    lines = [",".join(["t", *robot.joints])]
    lines += [",".join(repr(float(x)) for x in [t, *row]) for t, row in zip(ts, qs)]
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = tmp_path / "log.csv"
    path.write_text("\n".join(lines) + "\n")
    return robot, path, ts, qs


def test_odometry_equals_the_cli_replay_and_flags_the_slipping_wheel(tmp_path):
    robot, log, ts, qs = swerve_log(tmp_path, slip=4.0)
    printed = cli("odometry", "robots/swerve.yaml", "--encoders", str(log)).splitlines()
    header = printed[0].split(",")
    rows = [dict(zip(header, line.split(","))) for line in printed[1:]]
    odo = robot.odometry()
    slip_col = f"slip_{robot.wheels[0]}"
    flagged = []
    for i in range(1, len(ts)):
        u = odo.update(qs[i - 1], qs[i], ts[i] - ts[i - 1])
        row = rows[i]
        for k, name in enumerate(["x", "y", "z", "roll", "pitch", "yaw"]):
            assert float(f"{u['pose'][k]:.9e}") == float(row[name]), (i, name)
            assert float(f"{u['pose_covariance'][k, k]:.9e}") == float(row[f"var_{name}"])
        assert [str(int(s)) for s in u["slipped"]] == [row[f"slip_{w}"] for w in robot.wheels]
        if row[slip_col] == "1":
            flagged.append(ts[i])
        assert u["twist_covariance"].shape == (6, 6)
    # The slipping wheel is flagged in the intervals it slips in (ending 0.31 to 0.50 s),
    # and only then.
    assert [round(t, 2) for t in flagged] == [round(0.31 + 0.01 * i, 2) for i in range(20)]
    assert np.array_equal(odo.pose, u["pose"])


def test_slip_detection_keeps_the_estimate_closer_than_least_squares(tmp_path):
    robot, _, ts, clean = swerve_log(tmp_path / "clean", slip=0.0)
    _, _, _, slipped = swerve_log(tmp_path / "slipped", slip=4.0)
    poses = {}
    for name, qs, options in [
        ("truth", clean, {}),
        ("robust", slipped, {}),
        ("least_squares", slipped, {"least_squares": True}),
    ]:
        odo = robot.odometry(**options)
        for i in range(1, len(ts)):
            odo.update(qs[i - 1], qs[i], ts[i] - ts[i - 1])
        poses[name] = odo.pose
    err = {k: np.linalg.norm(poses[k][:2] - poses["truth"][:2]) for k in ("robust", "least_squares")}
    # Measured: 2.4 mm against 10.6 mm.
    assert err["robust"] < 0.5 * err["least_squares"], err


def test_odometry_input_errors_are_usage_errors():
    robot = awr.load("robots/roamer.yaml")
    with pytest.raises(awr.UsageError, match="no joint `nope`"):
        robot.odometry(measured=["nope"])
    odo = robot.odometry()
    q = np.zeros(len(robot.joints))
    with pytest.raises(awr.UsageError, match="not finite"):
        odo.update(q, q, 0.0)
    with pytest.raises(awr.UsageError, match="not both"):
        odo.update(q, q, 0.01, yaw_rate=0.1, heading=0.2)
