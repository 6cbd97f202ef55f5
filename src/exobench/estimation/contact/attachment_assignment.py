"""`assign_attachments`: a declared attachment takes the contact the residual cannot tell from it.

The search names the link whose most distal joint exceeds its threshold (METHOD.md 3.2). A
worn device's cuff pushes its thigh through the hip's yaw axis, which then sees nothing: the
residual of that push is the residual of a push on the hip roll's link above, or on the pelvis,
and the search, blind to the difference (`contact_observability`), may name either. A strapped
frame's wrench on the trunk is no single force at all, and the search may put the force it
sees on the head above it. Where the device is declared (`DeclaredAttachment`), the
declaration decides what the residual leaves open: contacts found on links above or below
declared links that no contact is on are moved there (each attachment's force, and moment for a
frame, at its anchors) when the joint least squares then explains the residual as well, to
within ``slack`` of the whitened cost per move (each row's unit its own noise). The moves are
judged together: two cuffs found on the hip rolls' links may fit only when both move. Contacts
elsewhere on the tree keep their link, and so does a contact the attachment cannot explain: an
unexpected push is not absorbed by a declared link that does not fit it.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.estimation.contact.attachment_forces import (
    DeclaredAttachment,
    attachment_columns,
    attachment_forces,
    force_columns,
)
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.estimation.contact.multi_contact import LocatedContact
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


def anchor_normal(
    robot: RobotModel, meshes: LinkMeshes | None, link: str, anchor: FloatArray
) -> FloatArray:
    """The outward normal of ``link``'s mesh nearest an anchor, in the link's joint frame.

    Args:
        robot: The robot model.
        meshes: Its link meshes (None: the robot has none).
        link: The link (its frame's name).
        anchor: The anchor in the link's frame [m].

    Returns:
        The unit normal (joint frame); the link frame's x axis where the link has no mesh
        (the rank does not hang on the tangent plane's exact tilt).
    """
    frame = robot.pinocchio.frames[robot.frame_id(link)]
    point = frame.placement.act(np.asarray(anchor, dtype=float))
    found = meshes.normal_near(int(frame.parentJoint), point) if meshes is not None else None
    return found if found is not None else np.asarray(frame.placement.rotation[:, 0], float)


def _on_one_branch(model: pin.Model, a: int, b: int) -> bool:
    """Whether joint ``a`` is ``b``'s ancestor or descendant (or ``b`` itself)."""
    return a in model.supports[b] or b in model.supports[a]


def _whitened_cost(blocks: list[FloatArray], weights: FloatArray, target: FloatArray) -> float:
    """What of the whitened residual ``target`` the columns ``blocks`` leave, squared [-]."""
    if not blocks:
        return float(target @ target)
    columns = np.hstack(blocks) * weights[:, None]
    solution = np.linalg.lstsq(columns, target, rcond=None)[0]
    left = target - columns @ solution
    return float(left @ left)


def assign_attachments(
    robot: RobotModel,
    data: pin.Data,
    q: FloatArray,
    residual: FloatArray,
    weights: FloatArray,
    attachments: Sequence[DeclaredAttachment],
    contacts: Sequence[LocatedContact],
    normals: dict[str, FloatArray],
    slack: float,
) -> tuple[LocatedContact, ...]:
    """The contacts with declared links substituted where the residual allows, forces refit.

    Every assignment is judged (each contact off the declared links staying, or moving to a
    declared link above or below it that no contact is on, one contact per link): its joint
    least squares' whitened cost, less ``slack`` for each contact moved; the least is kept.
    Then every contact on a declared link takes the attachment's force (at its anchors' mean,
    from one joint fit of every declared attachment and the other contacts at their points,
    `attachment_forces`, as without a move); the others keep the search's force.

    Args:
        robot: The robot model.
        data: Its data (work space).
        q: The configuration (the base state's estimate).
        residual: The observer's residual (the estimator's smoothed one), all rows.
        weights: Each row's whitening weight (the tracker's).
        attachments: The declared attachments.
        contacts: The contacts found.
        normals: Each declared link's surface normal at its anchors, its joint's axes (given
            to a contact moved there).
        slack: What each move may add to the whitened cost and still be made [-].

    Returns:
        The contacts, the strongest first.
    """
    model = robot.pinocchio
    joint_of = {
        link: int(model.frames[robot.frame_id(link)].parentJoint)
        for link in {a.link for a in attachments} | {c.link for c in contacts}
    }
    declared = {a.link for a in attachments}
    free = [a.link for a in attachments if all(c.link != a.link for c in contacts)]
    # Each contact off the declared links: where it may go (itself first, then each free
    # declared link on its branch of the tree); moves are judged together, since two cuffs
    # found on the hip rolls' links may fit only when both move.
    options = [
        [c.link]
        + [
            link
            for link in free
            if c.link not in declared and _on_one_branch(model, joint_of[c.link], joint_of[link])
        ]
        for c in contacts
    ]
    current = list(contacts)
    if any(len(o) > 1 for o in options):
        # Every hypothesis's columns from one pass of the kinematics: the attachments' at their
        # anchors, each contact's own at its point.
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        attached = {a.link: attachment_columns(robot, data, a)[1] for a in attachments}
        own = [
            None if c.link in declared else force_columns(robot, data, c.link, c.point_m)
            for c in contacts
        ]
        target = weights * residual
        best = np.inf
        for links in itertools.product(*options):
            moved = [link for link, c in zip(links, contacts, strict=True) if link != c.link]
            if len(set(moved)) < len(moved):
                continue  # two contacts on one declared link: not a hypothesis
            on_declared = [link for link in dict.fromkeys(links) if link in declared]
            blocks = [attached[link] for link in on_declared]
            blocks += [
                b
                for link, b in zip(links, own, strict=True)
                if link not in declared and b is not None
            ]
            # The joint least squares' whitened cost; each move earns ``slack``: the
            # declaration decides what the residual leaves open.
            score = _whitened_cost(blocks, weights, target) - slack * len(moved)
            if score < best:
                best = score
                current = [replace(c, link=link) for c, link in zip(contacts, links, strict=True)]
    # The forces as before any move: one joint fit of every declared attachment (found or not)
    # and the other contacts at their points.
    others = [(c.link, c.point_m) for c in current if c.link not in declared]
    final = attachment_forces(robot, data, q, residual, weights, attachments, others)
    by_link = {f.link: f for f in final.forces if any(c.link == f.link for c in current)}
    placed: list[LocatedContact] = []
    for contact, before in zip(current, contacts, strict=True):
        found = by_link.get(contact.link)
        if found is None:
            placed.append(contact)  # not on a declared link: the search's force, as found
            continue
        # A contact moved to its attachment takes the declared link's normal at the anchors.
        normal = (
            before.normal
            if before.link == contact.link
            else data.oMi[joint_of[contact.link]].rotation @ normals[contact.link]
        )
        placed.append(replace(contact, point_m=found.point_m, force_N=found.force_N, normal=normal))
    placed.sort(key=lambda c: -float(np.linalg.norm(c.force_N)))
    return tuple(placed)
