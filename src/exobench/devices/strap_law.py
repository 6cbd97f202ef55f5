"""The lumbar frame's strap and hinge-drive arithmetic, compiled: it runs every physics step.

`LumbarFrameMechanism.apply_forces` hands MuJoCo's arrays to `lumbar_frame_forces`, which
computes the straps' and the hinge drive's forces and adds their generalized forces to
``qfrc_applied`` in machine code (Numba): in Python each 3-vector operation costs more than the
arithmetic, and this runs every physics step. Every operation is written in the order of the
Python it replaced, and the generalized forces are summed as MuJoCo's ``mj_applyFT`` sums them,
so that the simulation is the same doubles (Numba contracts no multiply-add unless asked for
fast math).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def dof_chains(model: mujoco.MjModel) -> IntArray:
    """Each body's dofs from itself to the root, as ``mj_jac`` walks them.

    Bodies without dofs take their parent's chain; the world's is empty.

    Returns:
        ``(nbody, nv)``, each row ``-1`` padded.
    """
    chains = np.full((model.nbody, max(model.nv, 1)), -1, dtype=np.int64)
    for body in range(model.nbody):
        moving = body
        while moving and model.body_dofnum[moving] == 0:
            moving = int(model.body_parentid[moving])
        if not moving:
            continue
        dof = int(model.body_dofadr[moving] + model.body_dofnum[moving] - 1)
        k = 0
        while dof >= 0:
            chains[body, k] = dof
            dof = int(model.dof_parentid[dof])
            k += 1
    return chains


@njit(cache=True)
def strap_forces(
    site_xpos: FloatArray,
    cvel: FloatArray,
    subtree_com: FloatArray,
    xmat: FloatArray,
    sites: IntArray,
    bodies: IntArray,
    roots: IntArray,
    gains: FloatArray,
    group_rows: IntArray,
    forces: FloatArray,
    points: FloatArray,
    wrenches: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through LumbarFrameMechanism
    """Each strap's spring-damper force on the robot, and each group's net wrench.

    ``F = K Δp + C Δv`` on the robot at its anchor, ``Δp``, ``Δv`` the device anchor's offset
    and velocity relative to the robot's, ``K = k I + (k_ax − k) a aᵀ`` with ``a`` the robot
    link's z axis (the thigh's long axis for a cuff), likewise ``C``. A point's velocity is
    ``v + ω × (p − c)`` from MuJoCo's com-based body velocity ``(ω, v)`` about ``c``, the
    subtree centre of mass of the body's root.

    Args:
        site_xpos: ``data.site_xpos`` [m].
        cvel: ``data.cvel``.
        subtree_com: ``data.subtree_com`` [m].
        xmat: ``data.xmat``.
        sites: The ``n`` robot anchor sites, then the ``n`` device sites.
        bodies: The body of each of those sites.
        roots: The root body of each of those bodies.
        gains: ``(n, 4)``: ``k`` [N/m], ``c`` [N·s/m], ``k_ax − k``, ``c_ax − c``.
        group_rows: ``(groups, 2)``: the first and one-past-last strap of each robot body.
        forces: Out: ``(n, 3)`` each strap's force on the robot, world axes [N].
        points: Out: ``(n, 3)`` each robot anchor [m].
        wrenches: Out: ``(groups, 3, 3)`` each group's net force [N], its moment about its
            first anchor [N·m] and that anchor [m].
    """
    n = gains.shape[0]
    velocity = np.empty((2, 3))
    for i in range(n):
        for side in range(2):  # the robot's point, then the device's
            j = i + side * n
            site = sites[j]
            body = bodies[j]
            root = roots[j]
            wx, wy, wz = cvel[body, 0], cvel[body, 1], cvel[body, 2]
            vx, vy, vz = cvel[body, 3], cvel[body, 4], cvel[body, 5]
            lx = site_xpos[site, 0] - subtree_com[root, 0]
            ly = site_xpos[site, 1] - subtree_com[root, 1]
            lz = site_xpos[site, 2] - subtree_com[root, 2]
            velocity[side, 0] = vx + wy * lz - wz * ly
            velocity[side, 1] = vy + wz * lx - wx * lz
            velocity[side, 2] = vz + wx * ly - wy * lx
        robot_site = sites[i]
        device_site = sites[n + i]
        axis_body = bodies[i]
        dp0 = site_xpos[device_site, 0] - site_xpos[robot_site, 0]
        dp1 = site_xpos[device_site, 1] - site_xpos[robot_site, 1]
        dp2 = site_xpos[device_site, 2] - site_xpos[robot_site, 2]
        dv0 = velocity[1, 0] - velocity[0, 0]
        dv1 = velocity[1, 1] - velocity[0, 1]
        dv2 = velocity[1, 2] - velocity[0, 2]
        # The link's z axis: the third column of its rotation.
        a0, a1, a2 = xmat[axis_body, 2], xmat[axis_body, 5], xmat[axis_body, 8]
        along = a0 * dp0 + a1 * dp1 + a2 * dp2
        along_v = a0 * dv0 + a1 * dv1 + a2 * dv2
        k, c, dk, dc = gains[i, 0], gains[i, 1], gains[i, 2], gains[i, 3]
        axial = dk * along + dc * along_v
        forces[i, 0] = k * dp0 + c * dv0 + axial * a0
        forces[i, 1] = k * dp1 + c * dv1 + axial * a1
        forces[i, 2] = k * dp2 + c * dv2 + axial * a2
        for a in range(3):
            points[i, a] = site_xpos[robot_site, a]
    for g in range(group_rows.shape[0]):
        first, end = group_rows[g, 0], group_rows[g, 1]
        ox, oy, oz = points[first, 0], points[first, 1], points[first, 2]
        f0 = f1 = f2 = 0.0
        m0 = m1 = m2 = 0.0
        for r in range(first, end):
            fx, fy, fz = forces[r, 0], forces[r, 1], forces[r, 2]
            lx, ly, lz = points[r, 0] - ox, points[r, 1] - oy, points[r, 2] - oz
            f0, f1, f2 = f0 + fx, f1 + fy, f2 + fz
            m0, m1, m2 = m0 + ly * fz - lz * fy, m1 + lz * fx - lx * fz, m2 + lx * fy - ly * fx
        wrenches[g, 0, 0], wrenches[g, 0, 1], wrenches[g, 0, 2] = f0, f1, f2
        wrenches[g, 1, 0], wrenches[g, 1, 1], wrenches[g, 1, 2] = m0, m1, m2
        wrenches[g, 2, 0], wrenches[g, 2, 1], wrenches[g, 2, 2] = ox, oy, oz


@njit(cache=True)
def hinge_drive_forces(
    xmat: FloatArray,
    xpos: FloatArray,
    site_xpos: FloatArray,
    frame_body: int,
    arm_bodies: IntArray,
    cuff_sites: IntArray,
    thigh_bodies: IntArray,
    torques: FloatArray,
    forces: FloatArray,
    cuffs: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through LumbarFrameMechanism
    """The force each cuff passes to its thigh when its hinge is driven by a torque.

    A massless device in quasi-static balance: the cuff, free to slide, pushes its thigh at
    point ``C`` along ``n = ẑ_thigh × a`` (``a`` the hinge axis, the frame's −y) with
    ``f = τ / (((C − H) × n) · a)``, ``H`` the hinge; the frame passes the opposite force at
    ``C`` to the trunk.

    Args:
        xmat: ``data.xmat``.
        xpos: ``data.xpos`` [m].
        site_xpos: ``data.site_xpos`` [m].
        frame_body: The back frame's body.
        arm_bodies: Each side's thigh arm (its origin is the hinge).
        cuff_sites: Each side's cuff site on its arm.
        thigh_bodies: Each side's thigh.
        torques: Generalized torque on each hinge angle [N·m].
        forces: Out: ``(sides, 3)`` the force on each thigh, world axes [N] (zero where the
            torque is).
        cuffs: Out: ``(sides, 3)`` each cuff ``C`` [m].
    """
    # The hinge axis in the world: the frame's rotation applied to (0, −1, 0).
    ax0, ax1, ax2 = -xmat[frame_body, 1], -xmat[frame_body, 4], -xmat[frame_body, 7]
    for s in range(torques.shape[0]):
        cuff = cuff_sites[s]
        for a in range(3):
            cuffs[s, a] = site_xpos[cuff, a]
        torque = torques[s]
        if torque == 0.0:
            forces[s, 0] = forces[s, 1] = forces[s, 2] = 0.0
            continue
        thigh = thigh_bodies[s]
        t0, t1, t2 = xmat[thigh, 2], xmat[thigh, 5], xmat[thigh, 8]
        n0 = t1 * ax2 - t2 * ax1
        n1 = t2 * ax0 - t0 * ax2
        n2 = t0 * ax1 - t1 * ax0
        norm = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        n0, n1, n2 = n0 / norm, n1 / norm, n2 / norm
        arm = arm_bodies[s]
        r0 = cuffs[s, 0] - xpos[arm, 0]
        r1 = cuffs[s, 1] - xpos[arm, 1]
        r2 = cuffs[s, 2] - xpos[arm, 2]
        lever = (r1 * n2 - r2 * n1) * ax0 + (r2 * n0 - r0 * n2) * ax1 + (r0 * n1 - r1 * n0) * ax2
        share = torque / lever
        forces[s, 0] = n0 * share
        forces[s, 1] = n1 * share
        forces[s, 2] = n2 * share


@njit(cache=True, inline="always")
def _dot_skipping_zeros(
    x0: float, x1: float, x2: float, v: FloatArray
) -> float:  # pragma: no cover - compiled
    """``x · v`` summed as MuJoCo's ``mju_mulMatTVec`` sums it: a zero of ``v`` adds nothing."""
    total = 0.0
    if v[0] != 0.0:
        total += x0 * v[0]
    if v[1] != 0.0:
        total += x1 * v[1]
    if v[2] != 0.0:
        total += x2 * v[2]
    return total


@njit(cache=True)
def add_point_wrench(
    qfrc: FloatArray,
    cdof: FloatArray,
    subtree_com: FloatArray,
    root: int,
    chain: IntArray,
    point: FloatArray,
    force: FloatArray,
    moment: FloatArray,
) -> None:  # pragma: no cover - compiled; covered through LumbarFrameMechanism
    """``qfrc += J_pᵀ f + J_rᵀ m``, a wrench at a world point of a body: MuJoCo's ``mj_applyFT``.

    The Jacobian of a dof ``i`` of the body's chain is its com-based motion ``(ω_i, v_i)``
    (``data.cdof``) taken at the point, ``J_p = v_i + ω_i × (p − c)``, ``J_r = ω_i``, ``c`` the
    subtree centre of mass of the body's root; the sums are formed as ``mj_applyFT`` forms them
    (the force's part added, then the moment's), so that the result is the same doubles.

    Args:
        qfrc: The generalized force added to (``nv``).
        cdof: ``data.cdof``.
        subtree_com: ``data.subtree_com`` [m].
        root: The body's root body.
        chain: The dofs from the body to the root (``-1`` pads the end).
        point: The point [m].
        force: The force [N].
        moment: The moment [N·m].
    """
    o0 = point[0] - subtree_com[root, 0]
    o1 = point[1] - subtree_com[root, 1]
    o2 = point[2] - subtree_com[root, 2]
    for i in chain:
        if i < 0:
            break
        w0, w1, w2 = cdof[i, 0], cdof[i, 1], cdof[i, 2]
        p0 = cdof[i, 3] + (w1 * o2 - w2 * o1)
        p1 = cdof[i, 4] + (w2 * o0 - w0 * o2)
        p2 = cdof[i, 5] + (w0 * o1 - w1 * o0)
        qfrc[i] += _dot_skipping_zeros(p0, p1, p2, force)
        qfrc[i] += _dot_skipping_zeros(w0, w1, w2, moment)


@njit(cache=True)
def lumbar_frame_forces(
    data_arrays: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray],
    qfrc_applied: FloatArray,
    chains: IntArray,
    body_rootid: IntArray,
    sites: IntArray,
    bodies: IntArray,
    roots: IntArray,
    gains: FloatArray,
    group_rows: IntArray,
    group_bodies: IntArray,
    drive_bodies: IntArray,
    cuff_sites: IntArray,
    hinge_dofs: IntArray,
    torques: FloatArray,
    outputs: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray],
) -> None:  # pragma: no cover - compiled; covered through LumbarFrameMechanism
    """One physics step of the lumbar frame's forces, applied as ``mj_applyFT`` would.

    The straps (`strap_forces`): each group's wrench on its device body goes to
    ``qfrc_applied``, on its robot body to the robot buffer, which is then added to
    ``qfrc_applied``. The hinges' torques go to their dofs, and their actuators' share of the
    force on the robot (`hinge_drive_forces`) to the actuator buffer.

    Args:
        data_arrays: ``site_xpos``, ``xpos``, ``xmat``, ``cvel``, ``subtree_com``, ``cdof``.
        qfrc_applied: ``data.qfrc_applied``, added to.
        chains: ``(nbody, nv)`` each body's dofs to the root, ``-1`` padded.
        body_rootid: ``model.body_rootid``.
        sites: As `strap_forces`.
        bodies: As `strap_forces`.
        roots: As `strap_forces`.
        gains: As `strap_forces`.
        group_rows: As `strap_forces`.
        group_bodies: ``(groups, 2)`` each group's robot body and device body.
        drive_bodies: The back frame, the trunk, then each side's arm and thigh.
        cuff_sites: Each side's cuff site.
        hinge_dofs: Each side's hinge dof.
        torques: Generalized torque on each hinge angle [N·m].
        outputs: Out: the straps' ``forces``, ``points``, ``wrenches``, then the robot buffer,
            the actuator buffer (MuJoCo ``nv``, overwritten) and the drive's forces.
    """
    site_xpos, xpos, xmat, cvel, subtree_com, cdof = data_arrays
    forces, points, wrenches, robot_qfrc, actuator_qfrc, drive = outputs
    strap_forces(
        site_xpos,
        cvel,
        subtree_com,
        xmat,
        sites,
        bodies,
        roots,
        gains,
        group_rows,
        forces,
        points,
        wrenches,
    )
    robot_qfrc[:] = 0.0
    reaction = np.empty((2, 3))
    for g in range(group_rows.shape[0]):
        robot_body, device_body = group_bodies[g, 0], group_bodies[g, 1]
        for a in range(3):
            reaction[0, a] = -wrenches[g, 0, a]
            reaction[1, a] = -wrenches[g, 1, a]
        add_point_wrench(
            qfrc_applied,
            cdof,
            subtree_com,
            body_rootid[device_body],
            chains[device_body],
            wrenches[g, 2],
            reaction[0],
            reaction[1],
        )
        add_point_wrench(
            robot_qfrc,
            cdof,
            subtree_com,
            body_rootid[robot_body],
            chains[robot_body],
            wrenches[g, 2],
            wrenches[g, 0],
            wrenches[g, 1],
        )
    for i in range(qfrc_applied.size):
        qfrc_applied[i] += robot_qfrc[i]
    actuator_qfrc[:] = 0.0
    sides = torques.shape[0]
    driven = False
    for s in range(sides):
        qfrc_applied[hinge_dofs[s]] += torques[s]
        driven = driven or torques[s] != 0.0
    if not driven:
        return
    frame_body, trunk_body = drive_bodies[0], drive_bodies[1]
    arms = drive_bodies[2 : 2 + sides]
    thighs = drive_bodies[2 + sides : 2 + 2 * sides]
    cuffs = np.empty((sides, 3))
    hinge_drive_forces(
        xmat, xpos, site_xpos, frame_body, arms, cuff_sites, thighs, torques, drive, cuffs
    )
    zero = np.zeros(3)
    opposite = np.empty(3)
    for s in range(sides):
        if torques[s] == 0.0:
            continue
        thigh = thighs[s]
        add_point_wrench(
            actuator_qfrc,
            cdof,
            subtree_com,
            body_rootid[thigh],
            chains[thigh],
            cuffs[s],
            drive[s],
            zero,
        )
        for a in range(3):
            opposite[a] = -drive[s, a]
        add_point_wrench(
            actuator_qfrc,
            cdof,
            subtree_com,
            body_rootid[trunk_body],
            chains[trunk_body],
            cuffs[s],
            opposite,
            zero,
        )
