"""`exobench contact-sweep`: seeded random single contacts over the robot's links, each estimated.

Each contact is a push into a random point of a random link's surface (a point drawn on the
link's visual mesh, uniformly by area), within 30° of the surface's inward normal (a friction
cone), of a random strength, on the standing robot. The link search's thresholds come from one
contact-free run; every contact is then an `exobench contact` scenario of its own, and its
figures against the truth are collected: the share of the contact time the link is right, the
point's and the force's errors, the detection's latency.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import trimesh
from pydantic import Field, model_validator

from exobench.devices.contact_probe import ContactProbeConfig, ForcePoint
from exobench.estimation.contact.contact_detector import ContactDetectorConfig
from exobench.estimation.contact.contact_estimator import ContactEstimatorConfig
from exobench.estimation.contact.contact_point import LinkMeshes
from exobench.experiments.calibration import SWEPT_GROUPS
from exobench.experiments.contact_run import (
    ContactScenarioConfig,
    contact_thresholds,
    probed_figures,
    probed_run,
)
from exobench.experiments.progress import progress_bar
from exobench.io.config_file import MAX_SEED, StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.robot.model import RobotModel
from exobench.robot.standing_posture import solve_standing_posture


class ContactSweepConfig(StrictConfig):
    """Random single contacts.

    Attributes:
        count: How many contacts.
        seed: Seed of the draw (the same seed gives the same contacts).
        force_min_N: Weakest contact [N].
        force_max_N: Strongest contact [N].
        cone_deg: Largest angle of the push from the surface's inward normal [°].
        scenario: Everything else of each contact's scenario (its probe is replaced).
    """

    count: int = Field(default=50, ge=1, le=10000)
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


def touchable_links(robot: RobotModel, meshes: LinkMeshes) -> list[str]:
    """The links that may be pushed, the pelvis first.

    Those with a mesh among the calibration's joint groups (legs, waist, arms, neck: the hands'
    fingers are centimetres), the soles left out (they stand on the floor).
    """
    model = robot.pinocchio
    groups = robot.description.joint_groups
    soles = {sole.link for sole in robot.soles.values()}
    links = []
    for name in (j for g in SWEPT_GROUPS if g in groups for j in groups[g]):
        joint = int(model.getJointId(name))
        link = meshes.link_of(joint)
        if meshes.joint_mesh(joint) is not None and link not in soles:
            links.append(link)
    pelvis = robot.description.frames.get("pelvis")
    if pelvis and meshes.joint_mesh(1) is not None:
        links.insert(0, pelvis)
    return links


def random_pushes(
    robot: RobotModel, meshes: LinkMeshes, config: ContactSweepConfig
) -> list[ContactProbeConfig]:
    """The sweep's probes: a link, a point, a direction and a strength each, from the seed."""
    rng = np.random.default_rng(config.seed)
    model, data = robot.pinocchio, robot.create_data()
    # The probes' directions are in world axes at the start: the robot stands in its posture.
    pin.forwardKinematics(model, data, solve_standing_posture(robot).q)
    links = touchable_links(robot, meshes)
    probes = []
    for _ in range(config.count):
        link = links[int(rng.integers(len(links)))]
        frame = model.frames[robot.frame_id(link)]
        joint = int(frame.parentJoint)
        mesh = meshes.joint_mesh(joint)
        assert mesh is not None
        points, faces = trimesh.sample.sample_surface(mesh, 1, seed=int(rng.integers(2**31)))
        inward = -np.asarray(mesh.face_normals[faces[0]], dtype=float)
        # Uniform over the cone's solid angle about the inward normal.
        tilt = math.acos(
            1.0 - float(rng.uniform()) * (1.0 - math.cos(math.radians(config.cone_deg)))
        )
        turn = float(rng.uniform(0.0, 2.0 * math.pi))
        helper = np.array([1.0, 0.0, 0.0]) if abs(inward[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = np.cross(inward, helper)
        u /= np.linalg.norm(u)
        w = np.cross(inward, u)
        local = math.cos(tilt) * inward + math.sin(tilt) * (math.cos(turn) * u + math.sin(turn) * w)
        direction = data.oMi[joint].rotation @ local
        force = float(rng.uniform(config.force_min_N, config.force_max_N))
        point = frame.placement.actInv(points[0])
        probes.append(
            ContactProbeConfig(
                name="probe",
                link=link,
                point_in_link_m=(float(point[0]), float(point[1]), float(point[2])),
                direction=(float(direction[0]), float(direction[1]), float(direction[2])),
                profile=(
                    ForcePoint(time_s=0.0, force_N=0.0),
                    ForcePoint(time_s=1.0, force_N=0.0),
                    ForcePoint(time_s=1.1, force_N=force),
                    ForcePoint(time_s=2.0, force_N=force),
                    ForcePoint(time_s=2.1, force_N=0.0),
                ),
            )
        )
    return probes


def run_contact_sweep(
    config: ContactSweepConfig, out: Path, *, overwrite: bool = False, show_progress: bool = True
) -> dict[str, Any]:
    """Run the sweep into the run directory ``out``.

    Writes ``config.yaml``, ``contacts.csv`` (one row per contact: link, strength, fell,
    latency, force error, link accuracy, point error) and ``summary.json`` (the medians and the
    shares over all contacts, and each contact's figures).

    Returns:
        The content of ``summary.json``.
    """
    scenario = config.scenario.model_copy(
        update={"estimator": config.scenario.estimator.model_copy(update={"kind": "push"})}
    )
    with run_directory(out, overwrite) as folder:
        robot, thresholds = contact_thresholds(scenario, show_progress)
        meshes = LinkMeshes(robot)
        probes = random_pushes(robot, meshes, config)
        rows = []
        with progress_bar("contacts", len(probes), show_progress) as advance:
            for probe in probes:
                case = scenario.model_copy(update={"probe": probe})
                run, monitor = probed_run(case, robot, thresholds, meshes)
                figures, _, _, _ = probed_figures(case, robot, run, monitor)
                rows.append(
                    {
                        "link": probe.link,
                        "force_N": probe.profile[2].force_N,
                        "fell": run.fall().fell,
                        **{k: v for k, v in figures.items() if k != "contacts"},
                    }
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
            "link",
            "force_N",
            "fell",
            "detection_latency_s",
            "force_error_N",
            "link_accuracy",
            "point_error_median_m",
            "false_positive_s",
        ]
        lines = [",".join(columns)] + [
            ",".join("" if r[c] is None else str(r[c]) for c in columns) for r in rows
        ]
        (folder / "contacts.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        write_json(folder / "summary.json", summary)
    return summary
