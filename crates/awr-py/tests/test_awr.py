"""The awr Python package against the CLI it shares its crates with: constraints equal
`awr constraints --json` on every robot in robots/, errors carry the CLI's diagnostics with
line numbers, a batch equals one call per configuration, the batch releases the GIL, and
simulate's summary and columns equal `awr simulate`'s summary.json and CSV.

The CLI is `target/debug/awr` of this checkout (built by `cargo test`), or `$AWR_BIN`."""

import json
import math
import os
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import awr

REPO = Path(__file__).resolve().parents[3]
AWR_BIN = os.environ.get("AWR_BIN", str(REPO / "target" / "debug" / "awr"))
ROBOTS = sorted(p.name for p in (REPO / "robots").iterdir() if p.suffix in (".yaml", ".urdf")
                and not p.name.endswith(".overlay.yaml"))


@pytest.fixture(autouse=True)
def at_repo(monkeypatch):
    # Relative paths, as a user types them: the file names in diagnostics and summaries match.
    monkeypatch.chdir(REPO)


def cli(*args):
    out = subprocess.run([AWR_BIN, *args], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def clean(x):
    # The CLI prints rounding residue below 1e-15 as 0.
    return np.where(np.abs(x) < 1e-15, 0.0, x)


def test_every_robot_is_tested():
    assert len(ROBOTS) >= 8


@pytest.mark.parametrize("name", ROBOTS)
def test_constraints_equal_the_cli_json(name):
    path = f"robots/{name}"
    robot = awr.load(path)
    want = json.loads(cli("constraints", path, "--json"))
    assert robot.joints == want["joints"]
    assert robot.rows == want["rows"]
    assert robot.body_axes == want["body"]
    assert robot.name == want["robot"]
    p, q = robot.constraints()
    assert p.shape == (len(robot.rows), len(robot.body_axes))
    assert q.shape == (len(robot.rows), len(robot.joints))
    # Bit for bit: the CLI prints shortest round-trip decimals.
    assert clean(p).tolist() == want["P"]
    assert clean(q).tolist() == want["Q"]
    # At a configuration, named as the CLI's --q flags name it.
    values = {j: 0.1 * (i + 1) - 0.35 for i, j in enumerate(robot.joints)}
    flags = [a for j, v in values.items() for a in ("--q", f"{j}={v!r}")]
    want = json.loads(cli("constraints", path, "--json", *flags))
    p, q = robot.constraints(values)
    assert clean(p).tolist() == want["P"]
    assert clean(q).tolist() == want["Q"]
    # The same values as an array in `joints` order.
    p2, q2 = robot.constraints(np.array(list(values.values())))
    assert np.array_equal(p, p2) and np.array_equal(q, q2)


def test_load_errors_carry_file_element_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    text = (REPO / "robots" / "roamer.yaml").read_text().splitlines()
    # Break one wheel's radius.
    i = next(k for k, line in enumerate(text) if "radius: r," in line)
    text[i] = text[i].replace("radius: r,", "radius: -1.0,")
    bad.write_text("\n".join(text) + "\n")
    with pytest.raises(awr.LoadError) as e:
        awr.load(bad)
    d = e.value.diagnostics
    assert d, "no diagnostics"
    assert d[0]["file"] == str(bad)
    # The diagnostic points at the wheel joint whose radius is wrong.
    joint = max(k for k in range(i) if "- name: wheel" in text[k])
    assert d[0]["line"] == joint + 1
    assert d[0]["severity"] == "error"
    # The message is the CLI's rendering of the same diagnostics.
    out = subprocess.run([AWR_BIN, "check", str(bad)], capture_output=True, text=True)
    assert out.returncode == 1
    for diag in d:
        assert diag["message"] in out.stderr
    assert str(e.value).splitlines()[0] in out.stderr


def test_missing_file_and_bad_usage():
    with pytest.raises(awr.LoadError):
        awr.load("robots/no_such_robot.yaml")
    with pytest.raises(awr.UsageError):
        awr.load("robots/roamer.yaml", wheels=["no equals sign"])
    robot = awr.load("robots/roamer.yaml")
    with pytest.raises(awr.UsageError):
        robot.constraints({"no_such_joint": 1.0})
    with pytest.raises(awr.UsageError):
        robot.constraints(np.zeros(len(robot.joints) + 1))
    with pytest.raises(awr.UsageError):
        robot.controller("no_such_family")
    assert issubclass(awr.LoadError, awr.AwrError)
    assert issubclass(awr.UsageError, awr.AwrError)


def test_batch_equals_one_by_one():
    robot = awr.load("robots/roamer.yaml")
    rng = np.random.default_rng(7)
    qs = rng.uniform(-1.5, 1.5, size=(64, len(robot.joints)))
    p, q = robot.constraints_batch(qs)
    assert p.shape == (64, len(robot.rows), len(robot.body_axes))
    assert q.shape == (64, len(robot.rows), len(robot.joints))
    for k in range(len(qs)):
        pk, qk = robot.constraints(qs[k])
        assert np.array_equal(p[k], pk) and np.array_equal(q[k], qk)
    with pytest.raises(awr.UsageError):
        robot.constraints_batch(np.zeros((3, len(robot.joints) + 1)))


def test_batch_releases_the_gil():
    robot = awr.load("robots/roamer.yaml")
    qs = np.random.default_rng(1).uniform(-1, 1, size=(20000, len(robot.joints)))
    # Long enough that a thread holding the GIL would visibly block the other one.
    while True:
        t0 = time.perf_counter()
        robot.constraints_batch(qs)
        if time.perf_counter() - t0 > 0.2:
            break
        qs = np.concatenate([qs, qs])
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.05)
    start = time.perf_counter()
    robot.constraints_batch(qs)
    end = time.perf_counter()
    stop.set()
    worker.join()
    # The thread ran Python in the middle of the batch, which it cannot while the batch
    # holds the GIL.
    span = end - start
    inside = [t for t in ticks if start + 0.25 * span < t < end - 0.25 * span]
    assert inside, "no Python ran while constraints_batch ran"


def test_controller_step():
    robot = awr.load("robots/roamer.yaml")
    c = robot.controller("scheme2")
    q = np.full(len(robot.joints), 0.2)
    qdot, report = c.step(q, np.array([0.1, 0.0, 0.05]), z=np.zeros(len(robot.joints)))
    assert qdot.shape == (len(robot.joints),)
    assert set(report) == {"damped", "scaled", "scale", "degraded", "limited", "residual"}
    # The rates roll the wheels without slip: P xdot = Q qdot.
    p, qm = robot.constraints(q)
    assert np.allclose(p @ np.array([0.1, 0.0, 0.05]) * report["scale"], qm @ qdot, atol=1e-9)


def test_derive_generate_analyze_equal_the_cli():
    robot = awr.load("robots/roamer.yaml")
    assert robot.derive() == cli("derive", "robots/roamer.yaml")
    assert robot.derive("latex") == cli("derive", "robots/roamer.yaml", "--format", "latex")
    assert robot.analyze() == json.loads(cli("analyze", "robots/roamer.yaml", "--json"))
    assert "fn " in robot.generate()
    # The same module as the CLI's (whose header names the path it was given).
    module = cli("generate", "robots/roamer.yaml", "--sincos", "simd", "--bake-params")
    assert robot.generate(sincos="simd", bake_params=True) == module.replace(
        "robots/roamer.yaml", "roamer.yaml"
    )
    with pytest.raises(awr.UsageError, match="scalar, simd"):
        robot.generate(sincos="vector")


def assert_columns_equal_csv(run, path, printed):
    # Every column of `run` is its CSV's column, value by value as the CLI printed it
    # (`printed(name, x)`: the printed form, compared with the CSV's text or its float).
    csv = path.read_text().splitlines()
    header = csv[0].split(",")
    assert list(run.columns) == header
    rows = [line.split(",") for line in csv[1:]]
    for k, name in enumerate(header):
        col = run[name]
        assert len(col) == len(rows)
        want = [r[k] if isinstance(printed(name, 0.0), str) else float(r[k]) for r in rows]
        assert [printed(name, x) for x in col] == want, name


def test_simulate_equals_the_cli(tmp_path):
    robot = awr.load("robots/roamer.yaml")
    assert robot.builtin
    result = awr.simulate(robot)
    cli("simulate", "robots/roamer.yaml", "--out", str(tmp_path))
    want = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary == want
    assert result.model == "generated"
    def printed(name, x):
        # The planar CSV: t to 4 decimals, the flags as 0/1, everything else to 10 digits.
        if name == "t":
            return f"{x:.4f}"
        if name in ("damped", "scaled"):
            return str(int(x))
        return float(f"{x:.9e}")

    for run in result.runs:
        assert_columns_equal_csv(run, tmp_path / f"{run.family}.csv", printed)


def test_simulate_a_spatial_robot_equals_the_cli(tmp_path):
    # The rover loop: the naive and the spatial controller on the rough-ground scenario.
    robot = awr.load("robots/rocker_bogie.urdf")
    result = awr.simulate(robot)
    cli("simulate", "robots/rocker_bogie.urdf", "--out", str(tmp_path))
    want = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary == want
    assert [(r.family, r.plant) for r in result.runs] == [("naive", "kinematic"), ("spatial", "kinematic")]
    def printed(name, x):
        # The rover CSV: t as is, everything else to 9 decimals.
        return float(x) if name == "t" else float(f"{x:.9f}")

    for run in result.runs:
        assert run.summary == want[run.family]
        assert_columns_equal_csv(run, tmp_path / f"{run.family}.csv", printed)


def test_simulate_on_both_plants_equals_the_cli(tmp_path):
    robot = awr.load("robots/diffdrive.urdf")
    result = awr.simulate(robot, plant="both")
    cli("simulate", "robots/diffdrive.urdf", "--plant", "both", "--out", str(tmp_path))
    want = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary == want
    assert sorted(r.plant for r in result.runs) == ["kinematic", "rapier"]
    for run in result.runs:
        assert result[run.family, run.plant].summary == run.summary
        assert run.summary == want[run.plant][run.family]
        header = (tmp_path / run.plant / f"{run.family}.csv").read_text().splitlines()[0]
        assert list(run.columns) == header.split(",")
    with pytest.raises(KeyError, match="several plants"):
        result["inverse"]
    with pytest.raises(KeyError):
        result["inverse", "no_such_plant"]


def test_simulate_overrides_and_usage():
    robot = awr.load("robots/roamer.yaml")
    with pytest.raises(awr.UsageError):
        awr.simulate(robot, no_such_setting=1.0)
    with pytest.raises(awr.UsageError):
        awr.simulate(robot, plant="no_such_plant")
    with pytest.raises(awr.UsageError):
        awr.simulate(robot, mu=-1.0)
    one = awr.simulate(robot, families=["scheme1"])
    assert [r.family for r in one.runs] == ["scheme1"]
    assert math.isfinite(one["scheme1"].summary["path_rms_m"])
