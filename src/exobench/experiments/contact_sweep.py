"""`exobench contact-sweep`: seeded random contacts over the robot's links, each estimated.

Each contact is a push into a random point of a random link's surface (a point drawn on the
link's visual mesh, uniformly by area), within 30° of the surface's inward normal (a friction
cone, the direction held in the link's frame), of a random strength, on the standing robot or
during the lift. Only pushes a probe could give are drawn: the line the probe comes along
must reach the point from outside the robot, crossing no link's mesh on its way (the link's
own included) in the scenario's start posture; the small links the pelvis and the trunk
enclose (the waist's yaw link, the hips' first) are pushed where they show. With
``contacts_at_once`` above one, each case is that many pushes on different limbs (the torso
counts as one), arriving ``stagger_s`` apart and held together. The link search's thresholds
come from one contact-free run (of the same motion); every case is then an `exobench contact`
scenario of its own, and each contact's figures against the truth are collected: the share of
the contact time the link is right, the point's and the force's errors, the detection's
latency.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import trimesh
from numpy.typing import NDArray
from pydantic import Field, model_validator

from exobench.devices.contact_probe import ContactProbeConfig, held_profile
from exobench.errors import InvalidParameterError
from exobench.estimation.contact.contact_detector import ContactDetectorConfig
from exobench.estimation.contact.contact_estimator import ContactEstimatorConfig
from exobench.estimation.contact.contact_point import LinkMeshes, ray_is_blocked
from exobench.estimation.contact.multi_contact import candidate_links, limb_of_links
from exobench.estimation.contact.surface_samples import tangent_basis
from exobench.experiments.contact_run import (
    ContactScenarioConfig,
    contact_thresholds,
    probed_figures,
    probed_run,
    start_configuration,
)
from exobench.experiments.progress import progress_bar
from exobench.io.config_file import MAX_SEED, StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.robot.model import RobotModel

FloatArray = NDArray[np.float64]

CONTACT_FIGURES = ("force_error_N", "link_accuracy", "point_error_median_m")
"""Each contact's own figures in the table."""


class ContactSweepConfig(StrictConfig):
    """Random contacts.

    Attributes:
        count: How many cases.
        contacts_at_once: Pushes per case, each on another limb (the estimator's
            ``max_contacts`` is raised to it).
        stagger_s: Time between one push of a case and the next [s].
        seed: Seed of the draw (the same seed gives the same contacts).
        force_min_N: Weakest contact [N].
        force_max_N: Strongest contact [N].
        cone_deg: Largest angle of the push from the surface's inward normal [°].
        scenario: Everything else of each contact's scenario (its probe is replaced).
    """

    count: int = Field(default=50, ge=1, le=10000)
    contacts_at_once: int = Field(default=1, ge=1, le=3)
    stagger_s: float = Field(default=0.3, ge=0.0, le=5.0)
    seed: int = Field(default=0, ge=0, le=MAX_SEED)
    force_min_N: float = Field(default=5.0, gt=0.0)
    force_max_N: float = Field(default=60.0, gt=0.0, le=1000.0)
    cone_deg: float = Field(default=30.0, ge=0.0, lt=90.0)
    scenario: ContactScenarioConfig = ContactScenarioConfig(
        duration_s=2.6,
        # 5 N pushes must be seen: the base force's floor without a contact is under 1.5 N
        # with the default (perfect) sensing.
        estimator=ContactEstimatorConfig(detector=ContactDetectorConfig(on_N=3.0, off_N=1.5)),
    )

    @model_validator(mode="after")
    def _range(self) -> ContactSweepConfig:
        if self.force_min_N > self.force_max_N:
            raise ValueError("force_min_N must not exceed force_max_N")
        return self


DRAWS_PER_LINK = 200
"""Points drawn on a link before it counts as out of a probe's reach."""


def approach_is_clear(
    meshes: LinkMeshes, data: pin.Data, point_m: FloatArray, direction: FloatArray
) -> bool:
    """Whether a probe pushing along ``direction`` reaches ``point_m`` from outside the robot.

    The line back from the point, against the push, crosses no body's mesh (``data``'s
    placements, world axes) beyond `CLEARANCE_M` (the point's own surface).
    """
    joints = list(range(1, meshes.robot.pinocchio.njoints))
    return not ray_is_blocked(meshes, data, joints, point_m, -direction)


def _random_push(
    robot: RobotModel,
    meshes: LinkMeshes,
    data: pin.Data,
    link: str,
    config: ContactSweepConfig,
    rng: Any,
) -> tuple[tuple[float, float, float], tuple[float, float, float], float] | None:
    """A random push on ``link`` that a probe can give.

    A point of its surface, a direction and a strength; None where no point of
    `DRAWS_PER_LINK` was in reach. The point and the direction (in the cone about the
    surface's inward normal) are in the link's frame; ``data`` places the bodies in the
    posture the reach is judged in.
    """
    frame = robot.pinocchio.frames[robot.frame_id(link)]
    joint = int(frame.parentJoint)
    mesh = meshes.joint_mesh(joint)
    assert mesh is not None
    placement = data.oMi[joint]
    for _ in range(DRAWS_PER_LINK):
        points, faces = trimesh.sample.sample_surface(mesh, 1, seed=int(rng.integers(2**31)))
        inward = -np.asarray(mesh.face_normals[faces[0]], dtype=float)
        # Uniform over the cone's solid angle about the inward normal.
        cosine = 1.0 - float(rng.uniform()) * (1.0 - math.cos(math.radians(config.cone_deg)))
        tilt = math.acos(cosine)
        turn = float(rng.uniform(0.0, 2.0 * math.pi))
        u, w = tangent_basis(inward)
        local = math.cos(tilt) * inward + math.sin(tilt) * (math.cos(turn) * u + math.sin(turn) * w)
        force = float(rng.uniform(config.force_min_N, config.force_max_N))
        if not approach_is_clear(
            meshes, data, placement.act(points[0]), placement.rotation @ local
        ):
            continue
        # The mesh is in the joint's frame; the probe's point and direction in the link's.
        point = frame.placement.actInv(points[0])
        direction = frame.placement.rotation.T @ local
        return _triple(point), _triple(direction), force
    return None


def _triple(v: Any) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])


def random_pushes(
    robot: RobotModel, meshes: LinkMeshes, config: ContactSweepConfig, q: FloatArray | None = None
) -> list[tuple[ContactProbeConfig, ...]]:
    """The sweep's cases: ``contacts_at_once`` probes each, on different limbs, from the seed.

    Args:
        robot: The robot.
        meshes: Its link meshes.
        config: The sweep.
        q: The posture a probe's reach is judged in (None: the scenario's start).

    Raises:
        InvalidParameterError: If the robot has fewer limbs within a probe's reach than
            ``contacts_at_once``.
    """
    rng = np.random.default_rng(config.seed)
    data = robot.create_data()
    start = start_configuration(config.scenario, robot) if q is None else q
    pin.forwardKinematics(robot.pinocchio, data, start)
    links = candidate_links(robot, meshes)
    limb_of = limb_of_links(robot, links)
    n = config.contacts_at_once
    hold_end = 1.0 + (n - 1) * config.stagger_s + 1.0
    cases = []
    for _ in range(config.count):
        chosen: list[tuple[str, tuple[Any, ...]]] = []
        while len(chosen) < n:
            if len({limb_of[link] for link in links}) < n:
                raise InvalidParameterError(
                    f"contacts_at_once {n}: the robot has "
                    f"{len({limb_of[link] for link in links})} limbs a probe can push"
                )
            link = links[int(rng.integers(len(links)))]
            if any(limb_of[link] == limb_of[c] for c, _ in chosen):
                continue
            push = _random_push(robot, meshes, data, link, config, rng)
            if push is None:  # no point of it a probe reaches: not drawn again
                links = [k for k in links if k != link]
                continue
            chosen.append((link, push))
        probes = []
        for k, (link, (point, direction, force)) in enumerate(chosen):
            start_s = 1.0 + k * config.stagger_s
            probes.append(
                ContactProbeConfig(
                    name="probe" if n == 1 else f"probe{k + 1}",
                    link=link,
                    point_in_link_m=point,
                    direction=direction,
                    direction_in="link",
                    profile=held_profile(start_s, hold_end, force),
                )
            )
        cases.append(tuple(probes))
    return cases


def run_contact_sweep(
    config: ContactSweepConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the sweep into the run directory ``out``.

    Writes ``config.yaml``, ``contacts.csv`` (one row per contact: link, strength, fell,
    latency, force error, link accuracy, point error, the links the estimate named) and
    ``summary.json`` (the medians and the shares over all contacts, and each contact's figures).

    Returns:
        The content of ``summary.json``.
    """
    # At least one contact per push at once; more where the config asks (the tracker on single
    # pushes: `scenario: {estimator: {max_contacts: 3}}`).
    most = max(config.scenario.estimator.max_contacts, config.contacts_at_once)
    estimator = config.scenario.estimator.model_copy(update={"kind": "push", "max_contacts": most})
    longest = 2.6 + (config.contacts_at_once - 1) * config.stagger_s
    duration = max(config.scenario.duration_s, longest)
    scenario = config.scenario.model_copy(update={"estimator": estimator, "duration_s": duration})
    with run_directory(out, overwrite) as folder:
        robot, thresholds, detector = contact_thresholds(
            scenario, show_progress, check_probes=False
        )
        meshes = LinkMeshes(robot)
        cases = random_pushes(robot, meshes, config, start_configuration(scenario, robot))
        rows: list[dict[str, Any]] = []
        with progress_bar("cases", len(cases), show_progress) as advance:
            for probes in cases:
                case = scenario.model_copy(update={"probes": probes})
                run, monitor = probed_run(case, robot, thresholds, meshes, detector=detector)
                figures, _ = probed_figures(case, robot, run, monitor)
                fell = run.fall().fell
                rows.extend(
                    {
                        "case": len(rows) // len(probes),
                        "link": probe.link,
                        "force_N": probe.profile[2].force_N,
                        "fell": fell,
                        "detection_latency_s": figures["detection_latency_s"],
                        "false_positive_s": figures["false_positive_s"] / len(probes),
                        **{k: contact[k] for k in CONTACT_FIGURES},
                        "links_found": ";".join(contact["links_found"]),
                    }
                    for probe, contact in zip(probes, figures["contacts"], strict=True)
                )
                advance()
        standing = [r for r in rows if not r["fell"]]

        def median(key: str) -> float | None:
            values = [r[key] for r in standing if r[key] is not None]
            return float(np.median(values)) if values else None

        force_ok = [
            r["force_error_N"] <= max(1.0, 0.05 * r["force_N"])
            for r in standing
            if r["force_error_N"] is not None
        ]
        summary = {
            "motion": scenario.motion,
            "contacts_at_once": config.contacts_at_once,
            "count": len(rows),
            "fell": len(rows) - len(standing),
            "link_accuracy": float(np.mean([r["link_accuracy"] or 0.0 for r in standing]))
            if standing
            else None,
            "point_error_median_m": median("point_error_median_m"),
            "force_error_median_N": median("force_error_N"),
            "force_within_1N_or_5pct": float(np.mean(force_ok)) if force_ok else None,
            "detection_latency_median_s": median("detection_latency_s"),
            "false_positive_s": float(sum(r["false_positive_s"] for r in standing)),
            "contacts": rows,
        }
        write_resolved_config(folder / "config.yaml", config)
        columns = [
            "case",
            "link",
            "force_N",
            "fell",
            "detection_latency_s",
            "force_error_N",
            "link_accuracy",
            "point_error_median_m",
            "false_positive_s",
            "links_found",
        ]
        lines = [",".join(columns)] + [
            ",".join("" if r[c] is None else str(r[c]) for c in columns) for r in rows
        ]
        (folder / "contacts.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        write_json(folder / "summary.json", summary)
    return summary
