"""awr: model, derive and control articulated wheeled robots (the Rust crates, from Python)."""

from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike]
_Values = Union[Mapping[str, float], Sequence[float], npt.NDArray[np.float64]]

class AwrError(Exception):
    """Every error awr raises."""

    diagnostics: list[dict[str, Any]]
    """Each diagnostic: severity, file, line (or None), element, message, help."""

class LoadError(AwrError):
    """Bad input: a description, scenario or value is wrong."""

class UsageError(AwrError):
    """Bad usage: an argument is wrong."""

def load(
    path: _Path,
    *,
    wheels: Optional[Sequence[str]] = None,
    rollers: Optional[Sequence[str]] = None,
    posture: Optional[Sequence[str]] = None,
    overlay: Optional[_Path] = None,
    package_paths: Optional[Sequence[_Path]] = None,
) -> Robot:
    """Load a URDF or YAML description with the CLI's loading options
    (`wheels=["JOINT=RADIUS"]`, `rollers=["JOINT=ANGLE"]`, `posture=["JOINT"]`)."""

class Robot:
    """A loaded robot."""

    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def planar(self) -> bool: ...
    @property
    def joints(self) -> list[str]:
        """The constraint model's joints (the columns of Q), in assembled order."""
    @property
    def wheels(self) -> list[str]: ...
    @property
    def branches(self) -> list[str]: ...
    @property
    def rows(self) -> list[str]:
        """The rows of P and Q."""
    @property
    def body_axes(self) -> list[str]:
        """The columns of P (vx, vy, wz, …)."""
    @property
    def warnings(self) -> list[str]: ...
    @property
    def builtin(self) -> bool:
        """Whether simulate runs this robot's generated module."""
    def constraints(
        self, q: Optional[_Values] = None, gamma: Optional[_Values] = None
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """P (rows × body) and Q (rows × joints) at q (dict by joint name or array)."""
    def constraints_batch(
        self,
        qs: npt.NDArray[np.float64],
        gammas: Optional[npt.NDArray[np.float64]] = None,
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """P (n × rows × body) and Q (n × rows × joints) for qs (n × joints), GIL released."""
    def derive(self, format: str = "text") -> str:
        """The derivation: format "text", "markdown" or "latex"."""
    def generate(self, *, bake_params: bool = False, sincos: str = "scalar") -> str:
        """The generated Rust module."""
    def analyze(self, *, posture_range: Optional[Tuple[float, float]] = None) -> dict[str, Any]:
        """The analysis: the content of `awr analyze --json`."""
    def controller(self, family: str) -> Controller:
        """A controller of family "scheme1", "scheme2", "inverse" or "steered"."""
    def drive_layer(self, family: str, limits: Optional[dict[str, Any]] = None) -> DriveLayer:
        """The drive layer of a family; limits: a scenario's `drive:` keys (vx, vy, wz,
        timeout, joint_acceleration)."""
    def odometry(
        self,
        *,
        measured: Optional[list[str]] = None,
        pose: Optional[Tuple[float, float, float, float, float, float]] = None,
        least_squares: bool = False,
        huber_k: float = 2.0,
        min_sigma: float = 1e-3,
        iterations: int = 8,
        gyro_sigma: Optional[float] = None,
    ) -> Odometry:
        """Wheel odometry with slip detection, at pose [x, y, z, roll, pitch, yaw]."""

class Controller:
    @property
    def family(self) -> str: ...
    def step(
        self,
        q: npt.NDArray[np.float64],
        xdot: npt.NDArray[np.float64],
        *,
        gamma: Optional[npt.NDArray[np.float64]] = None,
        eta_dot: Optional[npt.NDArray[np.float64]] = None,
        z: Optional[npt.NDArray[np.float64]] = None,
        k_steer: float = 20.0,
        xddot: Optional[npt.NDArray[np.float64]] = None,
    ) -> Tuple[npt.NDArray[np.float64], dict[str, Any]]:
        """Joint rates for the body twist xdot at q, and the step's report."""

class DriveLayer:
    @property
    def family(self) -> str: ...
    @property
    def rates(self) -> npt.NDArray[np.float64]:
        """The previous joint-rate command."""
    def command(self, t: float, twist: npt.NDArray[np.float64]) -> None:
        """The body twist wanted from time t (s) on."""
    def step(
        self,
        t: float,
        q: npt.NDArray[np.float64],
        *,
        gamma: Optional[npt.NDArray[np.float64]] = None,
        eta_dot: Optional[npt.NDArray[np.float64]] = None,
        z: Optional[npt.NDArray[np.float64]] = None,
        k_steer: float = 20.0,
        xddot: Optional[npt.NDArray[np.float64]] = None,
        feedforward: Optional[npt.NDArray[np.float64]] = None,
    ) -> Tuple[npt.NDArray[np.float64], dict[str, Any]]:
        """One control period: joint rates and a report (the controller's keys and twist,
        stale, twist_limited, velocity_scale, acceleration_scale, steering_unfolded)."""

class Odometry:
    @property
    def pose(self) -> npt.NDArray[np.float64]:
        """[x, y, z, roll, pitch, yaw] (REP-103)."""
    @property
    def pose_covariance(self) -> npt.NDArray[np.float64]:
        """6 × 6, nav_msgs/Odometry pose.covariance."""
    def set_gyro_heading(self, heading: float) -> None: ...
    def update(
        self,
        q0: npt.NDArray[np.float64],
        q1: npt.NDArray[np.float64],
        dt: float,
        *,
        gamma: Optional[npt.NDArray[np.float64]] = None,
        yaw_rate: Optional[float] = None,
        heading: Optional[float] = None,
    ) -> dict[str, Any]:
        """One interval: twist, twist_covariance, scale, slipped, pose, pose_covariance."""

class Run:
    @property
    def family(self) -> str: ...
    @property
    def plant(self) -> str: ...
    @property
    def columns(self) -> dict[str, npt.NDArray[np.float64]]:
        """Every CSV column by its header name."""
    @property
    def summary(self) -> dict[str, Any]: ...
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]: ...

class Result:
    @property
    def scenario(self) -> str: ...
    @property
    def model(self) -> str:
        """"generated" or "interpreted"."""
    @property
    def summary(self) -> dict[str, Any]:
        """The content of summary.json."""
    @property
    def runs(self) -> list[Run]: ...
    @property
    def warnings(self) -> list[str]: ...
    def __getitem__(self, key: Union[str, Tuple[str, str]]) -> Run:
        """The run of a family (or rover controller) by name, or by (family, plant) when
        several plants ran."""

def simulate(
    robot: Robot,
    scenario: Optional[_Path] = None,
    *,
    plant: Optional[str] = None,
    families: Optional[Sequence[str]] = None,
    feedback: Optional[str] = None,
    interpreted: bool = False,
    **overrides: float,
) -> Result:
    """`awr simulate` of a robot on one plant ("kinematic" or "rapier") or "both"; a
    spatial robot runs the rover loop (runs "naive" and "spatial");
    overrides: mu, payload, substeps, drive_tau, armature, solver_iterations, pgs_iterations."""
