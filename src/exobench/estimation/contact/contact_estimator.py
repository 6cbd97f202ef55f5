"""`ContactEstimator`: the contact pipeline of METHOD.md Chapter 3 in one ``reset``/``step`` object.

Per reading: the base state (`BaseStateEstimator`), the generalized-momentum observer's residual
(`GeneralizedMomentumObserver`), detection on the base force (`ContactDetector`); while a contact
is on, the touched link (`ContactLinkSearch`, and the links below those it finds), the line of
action (`compute_lines_of_action`) and the contact point on the mesh (`locate_contact_point`,
`nearest_contact_point`). With ``max_contacts`` above one, the `MultiContactTracker` takes the
place of the last three: several contacts at once, each on a link's surface, their forces
apart (the base force is only their sum).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from pydantic import Field, model_validator

from exobench.estimation.contact.attachment_assignment import anchor_normal, assign_attachments
from exobench.estimation.contact.attachment_forces import DeclaredAttachment
from exobench.estimation.contact.base_state import BaseStateConfig, BaseStateEstimator
from exobench.estimation.contact.contact_detector import ContactDetector, ContactDetectorConfig
from exobench.estimation.contact.contact_link import ContactLinkSearch
from exobench.estimation.contact.contact_point import (
    ContactKind,
    ContactPoint,
    LinkMeshes,
    locate_contact_point,
    nearest_contact_point,
    ray_is_blocked,
)
from exobench.estimation.contact.joint_drives import JointDrives
from exobench.estimation.contact.line_of_action import LineOfAction, compute_lines_of_action
from exobench.estimation.contact.momentum_observer import GeneralizedMomentumObserver
from exobench.estimation.contact.multi_contact import (
    LocatedContact,
    MultiContactConfig,
    MultiContactTracker,
    candidate_links,
)
from exobench.io.config_file import StrictConfig
from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]


class ContactEstimatorConfig(StrictConfig):
    """The contact estimator's settings.

    Attributes:
        observer_gain_per_s: The momentum observer's gain ``K`` [1/s].
        detector: Detection thresholds.
        base_state: The base state's gains.
        kind: What touches the robot: ``push`` (a body against the surface) or ``pull`` (a
            probe, a strap or a hand that grips): which crossing of the mesh is the point.
        threshold_margin: Factor on each joint's largest contact-free residual [-].
        threshold_floor_Nm: Least joint threshold [N·m].
        location_smoothing_s: Time constant of the residual the link, the line and the point
            are found from [s] (0: the observer's own). Detection wants a fast observer, and
            a fast observer passes the torque sensors' noise on to the line's moment; the
            location reads the residual averaged over this time since the contact began.
        max_contacts: Most contacts told apart at once (1: the line-of-action estimate of a
            single contact; more: the `MultiContactTracker`).
        hidden_beyond_m: How far back along its line another candidate link's body hides a
            single contact's point (a push cannot reach it there) [m].
        alike_ratio: How many times the best line's unexplained residual another link's line
            may leave and still take a contact whose point the best's hides [-].
        multi: The multi-contact tracker's settings (``max_contacts`` above one).
        attachments: Where a worn device is declared strapped to the robot (its links and
            anchors; ``max_contacts`` above one): a contact found on such a link takes the
            force the joint least squares of every declared attachment and the other contacts
            gives it (`attachment_forces`), at the attachment's anchors; the links are the
            search's, but for a contact found above or below a declared link no contact is on
            that the attachment explains as well (`assign_attachments`).
        attachment_slack: How much more of the whitened residual (each row's unit its own
            noise) such a move may leave [-].
    """

    observer_gain_per_s: float = Field(default=150.0, gt=0.0, le=1000.0)
    detector: ContactDetectorConfig = ContactDetectorConfig(on_s=0.005)
    base_state: BaseStateConfig = BaseStateConfig()
    kind: ContactKind = "push"
    threshold_margin: float = Field(default=1.5, ge=1.0)
    threshold_floor_Nm: float = Field(default=0.15, gt=0.0)
    location_smoothing_s: float = Field(default=0.1, ge=0.0, le=2.0)
    location_motion_rad: float = Field(default=0.01, ge=0.0)
    max_contacts: int = Field(default=1, ge=1, le=6)
    hidden_beyond_m: float = Field(default=0.02, gt=0.0)
    alike_ratio: float = Field(default=3.0, ge=1.0)
    multi: MultiContactConfig = MultiContactConfig()
    attachments: tuple[DeclaredAttachment, ...] = ()
    attachment_slack: float = Field(default=1.0, ge=0.0)

    @model_validator(mode="after")
    def _attachments_need_several_contacts(self) -> ContactEstimatorConfig:
        if self.attachments and self.max_contacts < 2:
            raise ValueError(
                "declared attachments need max_contacts of 2 or more (a device holds the robot "
                "in several places)"
            )
        links = [a.link for a in self.attachments]
        if len(set(links)) < len(links):
            raise ValueError("declare each link's attachment once, all its anchors together")
        return self


def location_time_constant_s(smoothing_s: float, motion_rad: float, speed_rad_s: float) -> float:
    """The location average's time constant at a joint speed: ``τ / (1 + τ |q̇| / Δθ)`` [s].

    Over the average the fastest joint turns by about ``Δθ`` at most (``motion_rad``; 0: no
    limit), so that the residual averaged belongs to one configuration's Jacobian.

    Args:
        smoothing_s: ``τ``, the time constant at rest [s].
        motion_rad: ``Δθ`` [rad].
        speed_rad_s: The fastest joint's speed ``max|q̇|`` [rad/s].
    """
    if motion_rad <= 0:
        return smoothing_s
    return smoothing_s / (1.0 + smoothing_s * abs(speed_rad_s) / motion_rad)


@dataclass(frozen=True)
class ContactEstimate:
    """What the estimator says at one reading.

    Attributes:
        time_s: The reading's time [s].
        in_contact: Whether a contact is detected.
        force_N: The base rows' external force, world axes [N] (also without a contact).
        links: The links the search names, the one the line of action is on first (empty
            without a contact).
        line: The line of action (None without a contact).
        point: The contact point (None without a contact, or where the line misses).
        q: The base state's configuration.
        contacts: Every contact found, the strongest first: the one of ``line`` and ``point``
            for a single contact; each with its own force for several.
    """

    time_s: float
    in_contact: bool
    force_N: FloatArray
    links: tuple[str, ...]
    line: LineOfAction | None
    point: ContactPoint | None
    q: FloatArray
    contacts: tuple[LocatedContact, ...] = ()

    @property
    def link(self) -> str | None:
        """The touched link: the point's (it may lie in the searched link's subtree)."""
        if self.point is not None:
            return self.point.link
        return self.links[0] if self.links else None


def _unhidden_point(
    meshes: LinkMeshes,
    data: pin.Data,
    q: FloatArray,
    lines: list[LineOfAction],
    kind: ContactKind,
    hidden_beyond_m: float,
    alike_ratio: float,
) -> tuple[LineOfAction, ContactPoint] | None:
    """The best line whose crossing of its own link no other candidate's body hides.

    A push through a joint's axes loads none of them, and its link and the one above explain
    the residual about alike (the neck's yaw link and the trunk, a shoulder's first link and
    the trunk): the lines are one, each crossing its own link. A probe reaches the surface its
    line enters first, so a push cannot be where the line has gone through another candidate's
    body on its way (nor a pull where its line goes on through one). Of the lines that leave at
    most ``alike_ratio`` times the best's unexplained residual, in their order (the least
    first), the first whose point on its own link no other such line's link hides, farther
    than ``hidden_beyond_m`` back along it (None: fewer than two such lines, every one's point
    hidden, or none crossing its link). The margin spares the neighbours' meshes, which
    overlap at a joint, and the ratio keeps a line a few degrees off that grazes a finger from
    moving the contact onto the finger.

    ``data`` holds the bodies at ``q`` already (`compute_lines_of_action`'s pass).
    """
    alike = [c for c in lines if c.unexplained <= alike_ratio * lines[0].unexplained + 1e-12]
    if len(alike) < 2:
        return None
    joints = [meshes.robot.parent_joint(meshes.robot.frame_id(c.link)) for c in alike]
    for k, candidate in enumerate(alike):
        found = locate_contact_point(
            meshes, data, q, candidate, kind, subtree=False, kinematics=False
        )
        if found is None:
            continue
        away = -candidate.direction if kind == "push" else candidate.direction
        others = [j for i, j in enumerate(joints) if i != k and j != joints[k]]
        if not ray_is_blocked(meshes, data, others, found.point_m, away, hidden_beyond_m):
            return candidate, found
    return None


class ContactEstimator:
    """Detects, measures and locates a contact on the robot from its sensors.

    Args:
        robot: The robot model.
        thresholds_Nm: Per-joint thresholds of the link search [N·m]
            (`calibrate_joint_thresholds` on a contact-free run).
        config: The settings.
        meshes: The robot's link meshes (read from its description when None).
        drives: The joints' armature and viscous friction, for the observer (None: the rigid
            bodies alone).
    """

    def __init__(
        self,
        robot: RobotModel,
        thresholds_Nm: FloatArray,
        config: ContactEstimatorConfig | None = None,
        meshes: LinkMeshes | None = None,
        drives: JointDrives | None = None,
    ) -> None:
        self.config = config or ContactEstimatorConfig()
        c = self.config
        self.robot = robot
        self.base = BaseStateEstimator(robot, c.base_state)
        self.observer = GeneralizedMomentumObserver(robot, c.observer_gain_per_s, drives)
        self.detector = ContactDetector(c.detector)
        self.search = ContactLinkSearch(robot, thresholds_Nm)
        self.meshes = meshes or LinkMeshes(robot)
        self.tracker: MultiContactTracker | None = None
        if c.max_contacts > 1:
            self.tracker = MultiContactTracker(
                robot,
                self.meshes,
                candidate_links(robot, self.meshes),
                thresholds_Nm,
                c.kind,
                c.multi.model_copy(update={"max_contacts": c.max_contacts}),
            )
        self.data = robot.create_data()
        # Each declared link's normal at its anchors (an unknown link is refused now).
        self._attachment_normals = {
            a.link: anchor_normal(robot, self.meshes, a.link, np.mean(a.anchors_m, axis=0))
            for a in c.attachments
        }
        self._located = np.zeros(robot.pinocchio.nv)
        self._time_s = 0.0

    def _smoothed(
        self, residual: FloatArray, time_s: float, onset: bool, speed_rad_s: float
    ) -> FloatArray:
        """The residual averaged since the contact began (`location_time_constant_s`)."""
        dt, self._time_s = time_s - self._time_s, time_s
        c = self.config
        tau = location_time_constant_s(c.location_smoothing_s, c.location_motion_rad, speed_rad_s)
        if onset or tau <= 0:
            self._located = residual.copy()
        elif dt > 0:
            self._located += (1.0 - np.exp(-dt / tau)) * (residual - self._located)
        return self._located

    def reset(self, sensors: Sensors) -> ContactEstimate:
        """Start from a reading (no contact at the start)."""
        state = self.base.reset(sensors)
        self.observer.reset(state.q, state.v, sensors)
        self.detector.reset()
        if self.tracker is not None:
            self.tracker.reset()
        self._located, self._time_s = np.zeros_like(self._located), sensors.time_s
        return ContactEstimate(sensors.time_s, False, np.zeros(3), (), None, None, state.q)

    def step(self, sensors: Sensors) -> ContactEstimate:
        """Take a reading; the contact at its time."""
        state = self.base.step(sensors)
        residual = self.observer.step(state.q, state.v, sensors)
        force, _ = self.observer.base_wrench_world(state.q)
        was_on = self.detector.in_contact
        detection = self.detector.step(sensors.time_s, force)
        joint_speeds = np.abs(state.v[self.robot.base_dofs :])
        speed = float(joint_speeds.max()) if joint_speeds.size else 0.0
        located = self._smoothed(
            residual, sensors.time_s, detection.in_contact and not was_on, speed
        )
        if not detection.in_contact:
            if self.tracker is not None and was_on:
                self.tracker.reset()
            return ContactEstimate(sensors.time_s, False, force, (), None, None, state.q)
        if self.tracker is not None:
            return self._several(sensors.time_s, force, located, state.q)
        # A force the base feels and no joint does is on the base's own link.
        links = self.search.find(located[self.robot.base_dofs :]) or (self.search.root_link,)
        rotation = state.rotation
        located_force = rotation @ located[:3]
        if float(np.linalg.norm(located_force)) < 1e-6:
            return ContactEstimate(sensors.time_s, True, force, links, None, None, state.q)
        # One contact: the links a single force on them explains the residual best, first. The
        # candidates are those the search found (several where a strong push sways the robot
        # and loads its legs) and every link below them (a yaw link along its limb, whose joint
        # the force's lever hardly loads, leaves its parent exceeding instead). The first whose
        # line crosses its own surface is taken; failing that, the best line's point on its
        # subtree, or its link's surface nearest the line.
        candidates = [*links, *(c for k in links for c in self.search.child_links(k))]
        lines = sorted(
            compute_lines_of_action(
                self.robot,
                self.data,
                state.q,
                located,
                located_force,
                list(dict.fromkeys(candidates)),
            ),
            key=lambda candidate: candidate.unexplained,
        )
        line, point = lines[0], None
        seen = _unhidden_point(
            self.meshes,
            self.data,
            state.q,
            lines,
            self.config.kind,
            self.config.hidden_beyond_m,
            self.config.alike_ratio,
        )
        if seen is not None:
            line, point = seen
        for candidate in lines if point is None else ():
            # A subtree's point is taken for the best line only: the others try their own link.
            found = locate_contact_point(
                self.meshes,
                self.data,
                state.q,
                candidate,
                self.config.kind,
                subtree=candidate is lines[0],
                kinematics=False,  # the lines' pass placed the bodies at this q
            )
            if found is not None and not found.on_subtree:
                line, point = candidate, found
                break
            if found is not None and point is None and candidate is lines[0]:
                point = found
        if point is None:
            point = nearest_contact_point(self.meshes, self.data, state.q, line, self.config.kind)
        ranked = (line.link, *(k for k in links if k != line.link))
        contacts: tuple[LocatedContact, ...] = ()
        if point is not None:
            # One contact: its force is all the base rows feel.
            contacts = (LocatedContact(point.link, point.point_m, point.normal, force, ""),)
        return ContactEstimate(sensors.time_s, True, force, ranked, line, point, state.q, contacts)

    def _several(
        self, time_s: float, force: FloatArray, located: FloatArray, q: FloatArray
    ) -> ContactEstimate:
        """The `MultiContactTracker`'s contacts; ``point`` is the strongest's."""
        assert self.tracker is not None
        contacts = self.tracker.step(time_s, q, located)
        if not contacts:
            return ContactEstimate(time_s, True, force, (), None, None, q)
        if self.config.attachments:
            contacts = self._with_attachments(q, located, contacts)
        first = contacts[0]
        point = ContactPoint(first.link, first.point_m, first.normal, False)
        links = tuple(c.link for c in contacts)
        return ContactEstimate(time_s, True, force, links, None, point, q, contacts)

    def _with_attachments(
        self, q: FloatArray, located: FloatArray, contacts: tuple[LocatedContact, ...]
    ) -> tuple[LocatedContact, ...]:
        """The contacts on declared attachments' links with the attachments' forces.

        A contact the residual cannot tell from a declared link it is above or below moves
        there (`assign_attachments`).
        """
        assert self.tracker is not None
        return assign_attachments(
            self.robot,
            self.data,
            q,
            located,
            self.tracker.weights,
            self.config.attachments,
            contacts,
            self._attachment_normals,
            self.config.attachment_slack,
        )
