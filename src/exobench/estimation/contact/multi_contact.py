"""`MultiContactTracker`: up to a few simultaneous contacts, each on a link's surface.

The base rows of the momentum observer's residual hold the sum of all contact forces, so several
contacts cannot be told apart there; the joint rows can. A contact on a limb loads the joints
between it and the torso and no others, so each limb whose joints exceed their thresholds
carries a contact, on the link the depth-first search of METHOD.md 3.2 names or one next to it
(a joint whose axis the force passes through is blind to it: the link may lie up to three below
the most distal joint that sees it). What no limb explains is on the torso (the base's link, the
waist's, or a limb's first link pushed through its joint's axes): one contact there or, where
it still leaves the residual unexplained, another.

For a set of hypotheses (a point on a link's surface each), the forces are the non-negative
least squares over each contact's friction cone (its pyramid's edges), the rows whitened by
their noise (each joint by its threshold) and a small ridge against near-parallel contacts
cancelling each other (the contact particle filter's measurement model, Manuelli & Tedrake,
IROS 2016). Where a hypothesis sits is refined by its own line of action: the residual less the
other contacts' share gives the line (METHOD.md 3.3, corrected) in the link's frame, and the
line's crossing with the link's mesh on the pushing side is the new point. Which link of a
limb a contact is on is chosen by coordinate descent over the candidates, each refined first.

The search runs every `search_period_s`, and on every reading for `settle_s` after a limb starts
or stops exceeding its thresholds; in between, the contacts are tracked: each refined once from
where it was, the forces fitted anew.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydantic import Field
from scipy.optimize import nnls

from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_point import (
    RAY_REACH_M,
    ContactKind,
    LinkMeshes,
    mesh_crossings,
    pick_crossing,
)
from exobench.estimation.contact.surface_samples import (
    CONE_EDGES,
    LinkSurfaceSamples,
    SurfaceHypothesis,
    cross3,
    joint_jacobians,
)
from exobench.io.config_file import StrictConfig
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

TORSO_GROUP = "waist"
"""The joint group between the base and the limbs."""

BLIND_DEPTH = 3
"""How far below the most distal exceeding joint a contact's link may be (a shoulder's three
axes meet in one point: a force through it loads none of them)."""

UNEXPLAINED_FORCE = 2.0
"""Whitened base force the limbs' contacts may leave before a torso contact is tried [-]
(2 N at the default `base_force_scale_N`)."""

UNEXPLAINED_JOINT = 1.0
"""Whitened joint torque they may leave: a joint's threshold [-]."""

TORSO_GAIN = 0.5
"""A torso contact stays when it leaves at most this share of the cost without it [-]."""


def _torso_key(number: int) -> str:
    """The slot of the torso's ``number``-th contact (1: ``waist``, 2: ``waist/2``, ...)."""
    return TORSO_GROUP if number == 1 else f"{TORSO_GROUP}/{number}"


def _group(key: str) -> str:
    """The joint group a slot is on (a second torso contact's slot is on the torso too)."""
    return key.split("/")[0]


def _is_torso(key: str) -> bool:
    return _group(key) == TORSO_GROUP


class MultiContactConfig(StrictConfig):
    """The multi-contact tracker's settings.

    Attributes:
        max_contacts: Most contacts at once.
        cone_deg: Half-angle of the friction cone a force may lie in, from the surface's
            normal [°].
        ridge: Weight of the forces' squared norm against the whitened residual [1/N²].
        samples_per_link: Surface samples per link (the hypotheses a search starts from).
        min_force_N: Weakest force a contact keeps [N].
        base_force_scale_N: The base rows' force noise the residual is whitened with [N].
        base_moment_scale_Nm: The same for their moment [N·m].
        search_period_s: How often the candidates are searched again; in between, the
            contacts are tracked [s].
        settle_s: How long after a limb starts or stops seeing a contact the search runs on
            every reading (while a force ramps, the best candidate changes) [s].
    """

    max_contacts: int = Field(default=3, ge=1, le=6)
    cone_deg: float = Field(default=60.0, gt=0.0, lt=90.0)
    ridge: float = Field(default=1e-4, ge=0.0)
    samples_per_link: int = Field(default=300, ge=20, le=5000)
    min_force_N: float = Field(default=2.0, gt=0.0)
    base_force_scale_N: float = Field(default=1.0, gt=0.0)
    base_moment_scale_Nm: float = Field(default=0.3, gt=0.0)
    search_period_s: float = Field(default=0.05, ge=0.0)
    settle_s: float = Field(default=0.15, ge=0.0)


def residual_weights(config: MultiContactConfig, thresholds_Nm: FloatArray) -> FloatArray:
    """Each residual row's whitening weight: base force, base moment, each joint's [-].

    The base rows by their noise scales, each joint's by its threshold (its contact-free
    residual and friction), so that every row's unit is its own noise.
    """
    return np.concatenate(
        [
            np.full(3, 1.0 / config.base_force_scale_N),
            np.full(3, 1.0 / config.base_moment_scale_Nm),
            1.0 / np.asarray(thresholds_Nm, dtype=float),
        ]
    )


@dataclass(frozen=True)
class LocatedContact:
    """One contact found, world axes.

    Attributes:
        link: The link it is on.
        point_m: Where [m].
        normal: The surface's outward normal there [-].
        force_N: Its force [N].
        limb: The joint group it was found on (``waist`` for the torso; empty from the
            single-contact estimate).
    """

    link: str
    point_m: FloatArray
    normal: FloatArray
    force_N: FloatArray
    limb: str


@dataclass(frozen=True)
class _Fit:
    """Hypotheses by limb with their forces (NNLS over the cone edges)."""

    slots: dict[str, SurfaceHypothesis]
    cost: float
    weights: FloatArray  # the cone edges' weights, slot order

    def forces(self) -> dict[str, FloatArray]:
        """Each contact's force, its joint's axes [N]."""
        edges = CONE_EDGES
        return {
            limb: h.generators.T @ self.weights[k * edges : (k + 1) * edges]
            for k, (limb, h) in enumerate(self.slots.items())
        }


def contact_limbs(
    robot: RobotModel, joints: Sequence[int]
) -> tuple[dict[str, list[int]], set[int]]:
    """The robot's limbs (joint groups beside the torso) and its torso joints (base, waist).

    Args:
        robot: The robot model.
        joints: The joints whose links a contact may be on.

    Returns:
        Each limb's joints (Pinocchio indices), and the torso's.
    """
    model = robot.pinocchio
    groups = robot.description.joint_groups
    torso = {1} | {int(model.getJointId(n)) for n in groups.get(TORSO_GROUP, ())}
    candidates = set(joints)
    limbs: dict[str, list[int]] = {}
    for group, names in groups.items():
        if group == TORSO_GROUP:
            continue
        ids = [int(model.getJointId(n)) for n in names]
        if any(j in candidates for j in ids):
            limbs[group] = ids
    return limbs, torso


def limb_of_links(robot: RobotModel, links: Sequence[str]) -> dict[str, str]:
    """Which limb each link is on.

    Its joint group, ``torso`` for the base's and the waist's links (`contact_limbs`), the
    link itself for one in neither.
    """
    model = robot.pinocchio
    joint_of = {link: int(model.frames[robot.frame_id(link)].parentJoint) for link in links}
    limbs, torso = contact_limbs(robot, list(joint_of.values()))

    def limb(joint: int, link: str) -> str:
        named = (g for g, joints in limbs.items() if joint in joints)
        return next(named, "torso" if joint in torso else link)

    return {link: limb(joint, link) for link, joint in joint_of.items()}


class MultiContactTracker:
    """Finds and follows up to `max_contacts` contacts from the observer's residual.

    Args:
        robot: The robot model.
        meshes: Its link meshes.
        links: The links a contact may be on.
        thresholds_Nm: Per-joint thresholds (`calibrate_joint_thresholds`) [N·m]: whether a
            joint sees a contact, and its row's noise.
        kind: ``push`` or ``pull``.
        config: The settings.
    """

    def __init__(
        self,
        robot: RobotModel,
        meshes: LinkMeshes,
        links: Sequence[str],
        thresholds_Nm: FloatArray,
        kind: ContactKind = "push",
        config: MultiContactConfig | None = None,
    ) -> None:
        self.config = config or MultiContactConfig()
        c = self.config
        thresholds = np.asarray(thresholds_Nm, dtype=float)
        if thresholds.shape != (robot.n_joints,) or np.any(thresholds <= 0):
            raise InvalidParameterError(
                f"the contact tracker needs {robot.n_joints} positive thresholds [N·m]"
            )
        self.robot = robot
        self.kind: ContactKind = kind
        self.thresholds_Nm = thresholds
        self.samples = LinkSurfaceSamples(robot, meshes, links, c.samples_per_link)
        self.meshes = meshes
        self.data = robot.create_data()
        model = robot.pinocchio
        self._friction = float(np.tan(np.radians(c.cone_deg)))
        self._weights = residual_weights(c, thresholds)
        self._row = {int(model.getJointId(n)): k for k, n in enumerate(robot.joint_names)}
        self.limbs, self.torso = contact_limbs(robot, self.samples.joints)
        parents = [int(p) for p in model.parents]
        self._parents = parents
        candidates = set(self.samples.joints)
        # A torso contact: the base's or the waist's link, or a limb's first or second link
        # pushed through its joints' axes (which then see nothing: the hip roll's small link
        # beside the pelvis, pushed near the hip's axes).
        self._torso_candidates = [
            j
            for j in self.samples.joints
            if j in self.torso or parents[j] in self.torso or parents[parents[j]] in self.torso
        ]
        self._below: dict[int, list[int]] = {}
        for j in range(1, model.njoints):
            near, front = [], {j}
            for _ in range(BLIND_DEPTH):
                front = {k for k in range(1, model.njoints) if parents[k] in front}
                near += sorted(front & candidates)
            self._below[j] = near
        self._slots: dict[str, SurfaceHypothesis] = {}
        self._jacobians: dict[int, FloatArray] = {}
        self._raw: FloatArray = np.zeros(model.nv)
        self._seen: frozenset[str] = frozenset()
        self._searched_s = -np.inf
        self._changed_s = -np.inf

    @property
    def weights(self) -> FloatArray:
        """Each residual row's whitening weight: base force, base moment, each joint's [-]."""
        return self._weights

    def reset(self) -> None:
        """Forget every contact."""
        self._slots = {}
        self._seen = frozenset()
        self._searched_s = -np.inf
        self._changed_s = -np.inf

    # -- the measurement model ------------------------------------------------------------
    def _hypothesis(self, joint: int, point: FloatArray, normal: FloatArray) -> SurfaceHypothesis:
        return SurfaceHypothesis.at(joint, point, normal, self._friction, self.kind)

    def _point_jacobian(self, h: SurfaceHypothesis) -> FloatArray:
        """The point's translation rows (3 x nv, the joint's axes), not whitened."""
        return np.asarray(h.selector @ self._jacobians[h.joint])

    def _fit(self, slots: dict[str, SurfaceHypothesis], residual: FloatArray) -> _Fit:
        """The cone forces of ``slots`` that best explain the whitened ``residual``."""
        if not slots:
            return _Fit({}, float(residual @ residual), np.zeros(0))
        columns = np.concatenate(
            [(self._point_jacobian(h) * self._weights).T @ h.generators.T for h in slots.values()],
            axis=1,
        )
        n = columns.shape[1]
        stacked = np.vstack([columns, np.sqrt(self.config.ridge) * np.eye(n)])
        weights, norm = nnls(stacked, np.concatenate([residual, np.zeros(n)]), maxiter=50 * n)
        return _Fit(dict(slots), float(norm * norm), weights)

    def _refined(self, fit: _Fit, limb: str, exact: bool = False) -> SurfaceHypothesis:
        """``limb``'s hypothesis moved to where its line of action enters its link's surface.

        By the surface samples near the line (to about their spacing), or, ``exact``, by the
        line's crossing with the link's mesh (a ray query).
        """
        forces = fit.forces()
        h, force = fit.slots[limb], forces[limb]
        magnitude = float(np.linalg.norm(force))
        if magnitude < 1e-6:
            return h
        partial = self._raw.copy()
        for other, g in fit.slots.items():
            if other != limb:
                partial -= self._point_jacobian(g).T @ forces[other]
        jacobian = self._jacobians[h.joint]
        translational, rotational = jacobian[:3], jacobian[3:]
        left = partial - translational.T @ force
        moment = np.asarray(
            np.linalg.solve(rotational @ rotational.T + 1e-12 * np.eye(3), rotational @ left),
            dtype=float,
        )
        direction = force / magnitude
        nearest = cross3(force, moment) / magnitude**2  # METHOD.md 3.3: (F × n)/|F|²
        samples = self.samples
        if not exact:
            k = samples.nearest_on_line(
                h.joint, nearest, direction, self.kind, samples.spacing_m[h.joint]
            )
            if k is None:
                return h
            return self._hypothesis(
                h.joint, samples.points[h.joint][k], samples.normals[h.joint][k]
            )
        mesh = self.meshes.joint_triangles(h.joint)
        assert mesh is not None  # every sampled link has one
        points, _, normals, along = mesh_crossings(
            mesh, nearest - RAY_REACH_M * direction, direction
        )
        if not len(points):
            return h
        k = pick_crossing(normals, along, direction, self.kind)
        if k is None:
            return h
        return self._hypothesis(h.joint, np.asarray(points[k]), np.asarray(normals[k]))

    def _settled(
        self, fit: _Fit, limb: str, residual: FloatArray, rounds: int, exact: bool = False
    ) -> _Fit:
        """``limb``'s hypothesis refined until the cost stops falling (at most ``rounds``)."""
        # The mesh's own point may fit a hair worse than the nearest sample did (the sample's
        # normal, its cone): it is taken unless it costs more than 0.1 % more.
        slack = 1e-6 + 1e-3 * fit.cost if exact else 0.0
        for _ in range(rounds):
            moved = dict(fit.slots)
            moved[limb] = self._refined(fit, limb, exact)
            trial = self._fit(moved, residual)
            if trial.cost > fit.cost + slack:
                break
            fit = trial
        return fit

    def _screened(
        self, joint: int, slots: dict[str, SurfaceHypothesis], residual: FloatArray
    ) -> SurfaceHypothesis | None:
        """The best sample of one link with the other contacts' columns projected out."""
        w = self._weights
        jacobian = self._jacobians[joint] * w
        target = residual
        if slots:
            fixed = np.concatenate([(self._point_jacobian(h) * w).T for h in slots.values()], 1)
            basis, _ = np.linalg.qr(fixed)
            jacobian = jacobian - (jacobian @ basis) @ basis.T
            target = residual - basis @ (basis.T @ residual)
        found = self.samples.screen(
            joint, jacobian, target, self._friction, self.kind, self.config.ridge
        )
        return found.hypothesis if found is not None else None

    # -- the search -----------------------------------------------------------------------
    def _limb_candidates(self, limb: str, over: NDArray[np.bool_]) -> list[int]:
        """The depth-first search on a limb: the links a contact on it may be on.

        Its most distal exceeding joints' links, the link above each and those up to
        `BLIND_DEPTH` below.
        """
        joints = self.limbs[limb]
        exceeding = [j for j in joints if over[self._row[j]]]
        subtrees = self.robot.pinocchio.subtrees
        distal = [
            j for j in exceeding if not any(d != j and d in set(subtrees[j]) for d in exceeding)
        ]
        found: list[int] = []
        for j in distal:
            for k in (j, self._parents[j], *self._below[j]):
                if k in self.samples.links and k not in found:
                    found.append(k)
        return found

    def _choose(
        self,
        slots: dict[str, SurfaceHypothesis],
        options: dict[str, list[int]],
        residual: FloatArray,
    ) -> _Fit:
        """Coordinate descent: each limb's contact on the candidate link that fits best."""
        fit = self._fit(slots, residual)
        for _ in range(2):
            for limb in list(fit.slots):
                others = {k: h for k, h in fit.slots.items() if k != limb}
                best = self._settled(fit, limb, residual, 3)
                # The link it is on searched anew too: refining moves a point along its line
                # of action only, and a wrong force's line holds it in a wrong place.
                current = fit.slots[limb].joint
                trials = [best]
                for joint in (current, *(j for j in options.get(limb, ()) if j != current)):
                    start = self._screened(joint, others, residual)
                    if start is None:
                        continue
                    trials.append(
                        self._settled(
                            self._fit({**others, limb: start}, residual), limb, residual, 3
                        )
                    )
                best = min(trials, key=lambda t: t.cost)
                fit = self._fit({**others, limb: best.slots[limb]}, residual)
        return self._on_mesh(fit, residual)

    def _on_mesh(self, fit: _Fit, residual: FloatArray) -> _Fit:
        """Each contact's point on its link's mesh itself, not the nearest sample."""
        for limb in list(fit.slots):
            fit = self._settled(fit, limb, residual, 1, exact=True)
        return fit

    def _search(self, residual: FloatArray, over: NDArray[np.bool_]) -> _Fit:
        """Which limbs carry a contact, on which links; the torso's where they leave some."""
        slots: dict[str, SurfaceHypothesis] = {}
        options: dict[str, list[int]] = {}
        for limb in self.limbs:
            candidates = self._limb_candidates(limb, over)
            previous = self._slots.get(limb)
            if not candidates and previous is None:
                continue
            start = previous
            if start is None:
                others = {k: h for k, h in self._slots.items() if k != limb}
                start = next(
                    (s for j in candidates if (s := self._screened(j, others, residual))), None
                )
            if start is not None:
                slots[limb] = start
                options[limb] = candidates
        for key in self._slots:
            if _is_torso(key):
                slots[key] = self._slots[key]
                options[key] = self._torso_candidates
        slots = dict(list(slots.items())[: self.config.max_contacts])
        fit = self._choose(slots, options, residual)
        # What the limbs' contacts leave is on the torso: the base's link, the waist's, or a
        # limb's first links pushed through their joints' axes, which then see nothing (the
        # hip roll's link beside the pelvis, the shoulder pitch's beside the trunk). Two such
        # pushes are two torso contacts, each kept only where it halves the cost.
        while len(fit.slots) < self.config.max_contacts:
            left = residual - self._explained(fit)
            unexplained = (
                np.linalg.norm(left[:3]) > UNEXPLAINED_FORCE
                or np.max(np.abs(left[6:])) > UNEXPLAINED_JOINT
            )
            if not unexplained:
                break
            start = next(
                (
                    s
                    for j in self._torso_candidates
                    if (s := self._screened(j, fit.slots, residual))
                ),
                None,
            )
            if start is None:
                break
            key = next(
                k
                for n in range(1, self.config.max_contacts + 1)
                if (k := _torso_key(n)) not in fit.slots
            )
            trial = self._choose(
                {**fit.slots, key: start}, {**options, key: self._torso_candidates}, residual
            )
            forces = trial.forces()
            if not (
                trial.cost < TORSO_GAIN * fit.cost
                and np.linalg.norm(forces[key]) > self.config.min_force_N
            ):
                break
            fit = trial
            options[key] = self._torso_candidates
        return fit

    def _explained(self, fit: _Fit) -> FloatArray:
        """The whitened generalized force the fitted contacts account for."""
        explained = np.zeros_like(self._raw)
        for limb, force in fit.forces().items():
            explained += self._point_jacobian(fit.slots[limb]).T @ force
        weighted: FloatArray = explained * self._weights
        return weighted

    def step(
        self, time_s: float, q: FloatArray, residual: FloatArray
    ) -> tuple[LocatedContact, ...]:
        """The contacts at one reading, while a contact is detected.

        Args:
            time_s: The reading's time [s].
            q: The configuration (the base state's estimate).
            residual: The observer's residual, all rows (Pinocchio's velocity convention).

        Returns:
            The contacts found (the strongest first).
        """
        self._raw = np.asarray(residual, dtype=float)
        self._jacobians = joint_jacobians(self.robot, self.data, q, self.samples.joints)
        whitened = self._raw * self._weights
        over = np.abs(self._raw[self.robot.base_dofs :]) > self.thresholds_Nm
        seen = frozenset(limb for limb in self.limbs if self._limb_candidates(limb, over))
        if seen != self._seen:
            self._changed_s, self._seen = time_s, seen
        # While a contact comes or goes (its force ramps), every reading; then now and then.
        settling = time_s - self._changed_s < self.config.settle_s
        due = time_s - self._searched_s >= self.config.search_period_s
        if settling or due or not self._slots:
            fit = self._search(whitened, over)
            self._searched_s = time_s
        else:
            fit = self._on_mesh(self._fit(self._slots, whitened), whitened)
        forces = fit.forces()
        strong = {
            k: h
            for k, h in fit.slots.items()
            if np.linalg.norm(forces[k]) > 0.5 * self.config.min_force_N
        }
        if len(strong) < len(fit.slots):
            fit = self._fit(strong, whitened)
            forces = fit.forces()
        self._slots = fit.slots
        found = []
        for limb, h in fit.slots.items():
            placement = self.data.oMi[h.joint]
            found.append(
                LocatedContact(
                    self.samples.links[h.joint],
                    np.asarray(placement.act(h.point)),
                    np.asarray(placement.rotation @ h.normal),
                    np.asarray(placement.rotation @ forces[limb]),
                    _group(limb),
                )
            )
        found.sort(key=lambda c: -float(np.linalg.norm(c.force_N)))
        return tuple(found)


def candidate_links(robot: RobotModel, meshes: LinkMeshes) -> list[str]:
    """The links a contact may be on: every meshed link but the soles and the hands' fingers.

    The joint groups named ``*hand*`` hold fingers a few centimetres long; the soles stand on
    the floor (their force is the F/T sensors').
    """
    model = robot.pinocchio
    soles = {sole.link for sole in robot.soles.values()}
    fingers = {
        int(model.getJointId(n))
        for group, names in robot.description.joint_groups.items()
        if "hand" in group
        for n in names
    }
    pelvis = robot.description.frames.get("pelvis")
    links = []
    for joint in range(1, model.njoints):
        if joint in fingers or meshes.joint_mesh(joint) is None:
            continue
        link = meshes.link_of(joint)
        # The base's link by the name the description gives it (the simulator's body).
        if joint == 1 and pelvis and model.existFrame(pelvis):
            link = pelvis
        if link not in soles and link not in links:
            links.append(link)
    return links
