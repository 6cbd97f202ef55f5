"""Generalized forces by virtual work, the tests' truth for every contact Jacobian: each velocity
coordinate nudged either way, the points' motion and the links' turn measured by kinematics
alone (no Jacobian of Pinocchio's)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def world_point(robot, data, q, link, local):
    """A point fixed in ``link``'s frame, in world axes [m]."""
    pin.framesForwardKinematics(robot.pinocchio, data, q)
    return np.asarray(data.oMf[robot.frame_id(link)].act(np.asarray(local, dtype=float)))


def _rotation(robot, data, q, link):
    pin.framesForwardKinematics(robot.pinocchio, data, q)
    return np.array(data.oMf[robot.frame_id(link)].rotation)  # a copy: data is reused


def generalized_force(robot, q, forces=(), moments=(), step=1e-6):
    """``Σ J_pᵀ F + Σ J_ωᵀ M``: forces ``(link, local point, F)``, moments ``(link, M)``."""
    model, data = robot.pinocchio, robot.create_data()
    tau = np.zeros(model.nv)
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = step
        ahead, behind = pin.integrate(model, q, dv), pin.integrate(model, q, -dv)
        for link, local, force in forces:
            motion = world_point(robot, data, ahead, link, local) - world_point(
                robot, data, behind, link, local
            )
            tau[i] += np.asarray(force) @ motion / (2 * step)
        for link, moment in moments:
            turn = pin.log3(
                _rotation(robot, data, ahead, link) @ _rotation(robot, data, behind, link).T
            )
            tau[i] += np.asarray(moment) @ turn / (2 * step)
    return tau


def scrambled_posture(robot, seed, spread_rad=0.2):
    """The standing posture with every joint moved by up to ``spread_rad``, seeded [rad]."""
    from exobench.robot.standing_posture import solve_standing_posture

    rng = np.random.default_rng(seed)
    q = solve_standing_posture(robot).q.copy()
    q[7:] += rng.uniform(-spread_rad, spread_rad, robot.n_joints)
    return q
