"""`GeneralizedMomentumObserver`: the unexpected external forces on every row of the dynamics.

METHOD.md Chapter 3.1, the momentum-observer form. With ``p = M(q) v`` the generalized momentum,
the dynamics ``M v̇ + C v + g = Sᵀτ + Σ J_fᵀ F_f + τ_ext`` and ``Ṁ = C + Cᵀ`` give

    ṗ = Sᵀτ + Σ J_fᵀ F_f + Cᵀ(q, v) v − g(q) + τ_ext,

so the residual ``r = K (p − ∫ (Sᵀτ + Σ J_fᵀ F_f + Cᵀv − g + r) dt)`` obeys ``ṙ = K (τ_ext − r)``:
``τ_ext`` low-passed at ``K`` [1/s], without joint accelerations. ``F_f`` are the foot F/T
sensors' wrenches (the ground on the robot, in the sensor frame about its origin) and ``J_f``
their frames' LOCAL Jacobians; ``τ`` the joint torque sensors. The base rows (the free flyer's
six, which no motor drives) are the external wrench at the base: force in base axes and moment
about the base origin (`base_wrench_world` turns them to world axes). Discretely, over a period
``Δt`` with the inputs averaged over its two ends,

    r[k+1] = e^{−KΔt} r[k] + (1 − e^{−KΔt}) ((p[k+1] − p[k]) / Δt − ū),

with ``u = Sᵀτ + Σ J_fᵀF_f + Cᵀv − g``.

The joints' drives (`JointDrives`) complete the model: the armature is on the joints' diagonal
of ``M`` (``p_j += I_a,j v_j``; constant, so ``Ṁ`` and ``C`` are unchanged), and the gear's
viscous friction takes ``b_j v_j`` from the motor torque the sensor reads (``u_j −= b_j v_j``).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.joint_drives import JointDrives
from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


class GeneralizedMomentumObserver:
    """Estimates the external generalized force ``τ_ext`` (all rows) from the robot's sensors.

    Args:
        robot: The robot model (free-flyer base; loads it carries included as point masses).
        gain_per_s: Observer gain ``K`` [1/s].
        drives: The joints' armature and viscous friction (None: the rigid bodies alone).
    """

    def __init__(
        self, robot: RobotModel, gain_per_s: float = 50.0, drives: JointDrives | None = None
    ) -> None:
        if gain_per_s <= 0:
            raise InvalidParameterError("the observer gain [1/s] must be positive")
        self.robot = robot
        self.gain_per_s = gain_per_s
        self.drives = drives or JointDrives.none(robot.n_joints)
        if self.drives.armature_kgm2.size != robot.n_joints:
            raise InvalidParameterError(
                f"joint drives for {self.drives.armature_kgm2.size} joints given to a robot "
                f"with {robot.n_joints}"
            )
        model = robot.pinocchio
        self.data = model.createData()
        self.sensor_frames = {
            side: robot.frame_id(robot.frame_name(f"{side}_ft_sensor")) for side in robot.soles
        }
        self.residual = np.zeros(model.nv)
        self._momentum = np.zeros(model.nv)
        self._input = np.zeros(model.nv)
        self._time_s = 0.0
        self._wrench = np.zeros(6)  # a foot's wrench, force then moment (reused)
        self._rest = np.zeros(model.nv)

    def _terms(
        self, q: FloatArray, v: FloatArray, sensors: Sensors
    ) -> tuple[FloatArray, FloatArray]:
        """``p = M v`` and ``u = Sᵀτ + Σ J_fᵀF_f + Cᵀv − g`` at a state and a reading."""
        model, data = self.robot.pinocchio, self.data
        gravity = np.array(pin.computeGeneralizedGravity(model, data, q))
        # M v without forming M: RNEA at zero velocity with v as the acceleration is M v + g.
        momentum = np.array(pin.rnea(model, data, q, self._rest, v)) - gravity
        joints = self.robot.base_dofs
        velocities = v[joints:]
        momentum[joints:] += self.drives.armature_kgm2 * velocities
        coriolis = pin.computeCoriolisMatrix(model, data, q, v)
        u = coriolis.T @ v - gravity
        u[joints:] += sensors.joint_torques_Nm - self.drives.viscous_Nms_per_rad * velocities
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        spatial = self._wrench
        for side, frame in self.sensor_frames.items():
            wrench = sensors.foot_wrenches.get(side)
            if wrench is None:
                continue
            jacobian = pin.getFrameJacobian(model, data, frame, pin.ReferenceFrame.LOCAL)
            spatial[:3], spatial[3:] = wrench.force_N, wrench.moment_Nm
            u += jacobian.T @ spatial
        return momentum, u

    def reset(self, q: FloatArray, v: FloatArray, sensors: Sensors) -> FloatArray:
        """Start at a state: the residual at zero (no contact assumed at the start)."""
        self._momentum, self._input = self._terms(q, v, sensors)
        self._time_s = sensors.time_s
        self.residual = np.zeros(self.robot.pinocchio.nv)
        return self.residual

    def step(self, q: FloatArray, v: FloatArray, sensors: Sensors) -> FloatArray:
        """Take the state and the reading at the end of a period; the residual ``≈ τ_ext``."""
        dt = sensors.time_s - self._time_s
        momentum, u = self._terms(q, v, sensors)
        if dt > 0:
            decay = math.exp(-self.gain_per_s * dt)
            rate = (momentum - self._momentum) / dt
            self.residual = decay * self.residual + (1.0 - decay) * (rate - 0.5 * (u + self._input))
        self._momentum, self._input, self._time_s = momentum, u, sensors.time_s
        return self.residual

    def base_wrench_world(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The base rows as a world wrench: force [N], moment about the base origin [N·m]."""
        rotation = pin.Quaternion(q[3:7]).toRotationMatrix()
        return rotation @ self.residual[:3], rotation @ self.residual[3:6]
