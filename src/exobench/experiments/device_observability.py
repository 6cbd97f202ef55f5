"""`device_observability`: whether the robot's sensors could locate a worn device's contacts.

A worn device holds the robot at its fitted anchors: a cuff through one (a force), a strapped
frame through several (a wrench). Two hypotheses of the same contacts are judged on the
observer's residual rows (`contact_observability`), at the device's true forces:

- ``declared``: the anchors known (the estimator's `DeclaredAttachment`): forces and moments.
- ``points_searched``: each single-anchor contact's point searched on its link's surface as
  well (two coordinates in the tangent plane of the link's mesh at the anchor); a wrench has no
  point to search (its reference point is arbitrary).

The second is what locating the contacts "from proprioception alone" asks of the residual; the
summary says at how many of the supported hold's readings its unknowns are all seen and, where
not, which combination is blind.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import RobotModelError
from exobench.estimation.contact.attachment_assignment import anchor_normal
from exobench.estimation.contact.attachment_forces import DeclaredAttachment
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.estimation.contact.observability import (
    ContactUnknowns,
    Observability,
    contact_observability,
)
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

READINGS_JUDGED = 40
"""How many readings of the supported hold are judged, evenly spread [-]."""


def device_observability(
    robot: RobotModel,
    attachments: Sequence[DeclaredAttachment],
    truths: Sequence[Any],
    times: FloatArray,
    configurations: Sequence[FloatArray],
    weights: FloatArray | None = None,
) -> dict[str, Any] | None:
    """The ``declared`` and ``points_searched`` hypotheses judged over the supported hold.

    Args:
        robot: The robot model.
        attachments: The device's anchors by robot link (`device_attachments`).
        truths: The device's contacts' truth at the readings (`ProbeTruth`, one per attachment,
            its ``supported`` readings set); others are passed over.
        times: The readings' times [s].
        configurations: The estimator's configuration at each reading.
        weights: The residual rows' whitening weights (`residual_weights`).

    Returns:
        The summary's ``device_observability`` block, or None without a supported reading.
    """
    anchors_by_link = {
        a.link: [np.asarray(p, dtype=float) for p in a.anchors_m] for a in attachments
    }
    # Per link: the forces of every device holding it summed, their points averaged.
    forces: dict[str, FloatArray] = {}
    points: dict[str, list[FloatArray]] = {}
    supported: list[NDArray[np.bool_]] = []
    for truth in truths:
        if truth.link not in anchors_by_link or truth.supported is None:
            continue
        forces[truth.link] = forces.get(truth.link, 0.0) + np.asarray(truth.force_N, float)
        points.setdefault(truth.link, []).append(np.asarray(truth.point_m, dtype=float))
        supported.append(np.asarray(truth.supported, dtype=bool))
    if not forces:
        return None
    held = np.flatnonzero(np.logical_and.reduce(supported))
    if held.size == 0:
        return None
    spread = np.linspace(0, held.size - 1, min(READINGS_JUDGED, held.size)).round()
    picked = held[np.unique(spread.astype(int))]
    try:
        meshes: LinkMeshes | None = LinkMeshes(robot)
    except RobotModelError:
        meshes = None  # a description without visual meshes: each link's x axis stands in
    model, data = robot.pinocchio, robot.create_data()
    normals = {
        link: anchor_normal(robot, meshes, link, anchors[0])
        for link, anchors in anchors_by_link.items()
        if len(anchors) == 1
    }
    judged: dict[str, list[Observability]] = {"declared": [], "points_searched": []}
    for k in picked:
        q = np.asarray(configurations[int(k)], dtype=float)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        declared, searched = [], []
        for link, force in forces.items():
            several = len(anchors_by_link[link]) > 1
            contact = ContactUnknowns(
                name=link,
                link=link,
                point_m=np.mean([p[k] for p in points[link]], axis=0),
                force_N=force[k],
                moment=several,
            )
            declared.append(contact)
            if several:
                searched.append(contact)
                continue
            joint = int(model.frames[robot.frame_id(link)].parentJoint)
            normal = data.oMi[joint].rotation @ normals[link]
            searched.append(
                ContactUnknowns(contact.name, link, contact.point_m, contact.force_N, False, normal)
            )
        for name, hypothesis in (("declared", declared), ("points_searched", searched)):
            judged[name].append(contact_observability(robot, data, q, hypothesis, weights))
    middle = len(picked) // 2
    return {
        "readings_judged": int(picked.size),
        "reading_time_s": float(times[int(picked[middle])]),
        **{
            name: {
                **results[middle].as_json(),
                "observable_share": float(np.mean([r.observable for r in results])),
            }
            for name, results in judged.items()
        },
    }
