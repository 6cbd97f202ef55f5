"""How hard the evaluated device pushes the robot in step 1, from the robot's sensors alone.

Issue 15's item 4 inside the evaluation. After the steps, step 1's readings go through the
contact estimator's front end as they would on the robot: the base state
(`BaseStateEstimator`) and the generalized-momentum observer's residual
(`GeneralizedMomentumObserver`). The device is declared where its fit straps it
(`DeclaredAttachment`: the back frame's anchors on the trunk, each cuff's on its thigh), so its
contacts are excluded from the search by configuration: each reading's residual is explained by
the frame's wrench and the cuffs' forces (`attachment_forces`), and what they leave, turned into
the world as the base's force, goes to a `ContactDetector`: with nothing else touching the
robot, every detection on it is a false one. The rows are whitened as the multi-contact
tracker whitens them (`residual_weights`), the joints' by thresholds from step 2's readings (the
same motion replayed without the device: the contact-free run), and the detector's thresholds
are raised above that run's base force: `contact_free_calibration`, a contact scenario's own.

Against the device's logged strap and cuff forces, each link's summed (`device_contact_truths`):
the force error over the supported hold (`supported_readings`) and over the whole step.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.estimation.contact.attachment_forces import DeclaredAttachment, attachment_forces
from exobench.estimation.contact.base_state import BaseState, BaseStateEstimator
from exobench.estimation.contact.contact_detector import ContactDetector, ContactDetectorConfig
from exobench.estimation.contact.contact_estimator import (
    ContactEstimate,
    ContactEstimator,
    ContactEstimatorConfig,
)
from exobench.estimation.contact.momentum_observer import GeneralizedMomentumObserver
from exobench.estimation.contact.multi_contact import residual_weights
from exobench.experiments.contact_run import (
    contact_free_calibration,
    device_attachments,
    device_contact_truths,
    nominal_joint_drives,
)
from exobench.experiments.device_observability import device_observability
from exobench.experiments.scenario import ScenarioRun
from exobench.experiments.sensor_table import sensors_from_row
from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel
from exobench.sim.config import SimConfig

FloatArray = NDArray[np.float64]

SETTINGS = ContactEstimatorConfig(kind="push", max_contacts=3)
"""The estimator's settings (gain, detector, threshold margin and floor, whitening scales)."""


def _readings(robot: RobotModel, table: FloatArray) -> list[Sensors]:
    """A run's sensor table (`sensor_columns`) as the readings the robot gave."""
    return [sensors_from_row(robot, row) for row in table]


def _front_end(
    robot: RobotModel, sim: SimConfig, readings: list[Sensors]
) -> tuple[list[BaseState], FloatArray, FloatArray]:
    """The base states, the observer's residuals and the times of a run's readings."""
    base = BaseStateEstimator(robot, SETTINGS.base_state)
    observer = GeneralizedMomentumObserver(
        robot, SETTINGS.observer_gain_per_s, nominal_joint_drives(robot, sim)
    )
    state = base.reset(readings[0])
    observer.reset(state.q, state.v, readings[0])
    states, residuals = [state], [observer.residual.copy()]
    for reading in readings[1:]:
        state = base.step(reading)
        states.append(state)
        residuals.append(observer.step(state.q, state.v, reading).copy())
    return states, np.array(residuals), np.array([reading.time_s for reading in readings])


def searched_contacts(
    robot: RobotModel,
    sim: SimConfig,
    readings: list[Sensors],
    thresholds: FloatArray,
    detector: ContactDetectorConfig,
    attachments: tuple[DeclaredAttachment, ...],
) -> list[ContactEstimate]:
    """The whole contact estimator over a run's readings, the attachments declared.

    As on the robot: every reading in turn, three contacts at most, the links the search's
    (a contact above or below a declared link moved there where the residual cannot tell,
    `assign_attachments`), the thresholds and the detector a contact-free run's.
    """
    settings = SETTINGS.model_copy(update={"detector": detector, "attachments": attachments})
    estimator = ContactEstimator(
        robot, thresholds, settings, drives=nominal_joint_drives(robot, sim)
    )
    estimates = [estimator.reset(readings[0])]
    estimates += [estimator.step(reading) for reading in readings[1:]]
    return estimates


def estimate_device_contacts(
    robot: RobotModel,
    sim: SimConfig,
    step1: ScenarioRun,
    step2: ScenarioRun,
    search: bool = False,
) -> dict[str, Any]:
    """The device's forces on the robot in step 1, estimated, against their truth.

    Args:
        robot: The robot as the controller knows it (the loads included).
        sim: The simulated world (the joints' data sheet gives the observer's drives).
        step1: Step 1's run (the device worn, its truth logged).
        step2: The kept replay of step 2 (no device: the contact-free run).
        search: Also run the whole estimator (`searched_contacts`): each link's share of the
            supported hold the search finds it, the force found there, any other contact.

    Returns:
        ``device_contacts.json``'s figures (``skipped`` with the reason for a device that
        touches the robot nowhere).
    """
    attachments = device_attachments(step1.plant.scene.devices)
    if not attachments:
        return {"skipped": "the device acts through generalized forces only: it has no contacts"}
    _, free, free_times = _front_end(robot, sim, _readings(robot, step2.series))
    thresholds, detected = contact_free_calibration(robot, free, free_times, SETTINGS)
    detector = ContactDetector(detected)
    weights = residual_weights(SETTINGS.multi, thresholds)
    readings = _readings(robot, step1.series)
    states, residuals, times = _front_end(robot, sim, readings)
    data = robot.create_data()
    forces = np.zeros((len(attachments), times.size, 3))
    unexpected = np.zeros(times.size, dtype=bool)
    detector.reset()
    for k, (state, residual) in enumerate(zip(states, residuals, strict=True)):
        fit = attachment_forces(robot, data, state.q, residual, weights, attachments)
        for a, found in enumerate(fit.forces):
            forces[a, k] = found.force_N
        left = residual - fit.explained
        rotation = pin.Quaternion(state.q[3:7]).toRotationMatrix()
        unexpected[k] = detector.step(float(times[k]), rotation @ left[:3]).in_contact
    searched = (
        searched_contacts(robot, sim, readings, thresholds, detected, attachments)
        if search
        else None
    )
    # The truth placed by the estimated configurations, as a contact scenario's.
    placed = device_contact_truths(step1, robot, times, [state.q for state in states])
    truths = {t.link: t for t in placed}
    period = float(np.median(np.diff(times))) if times.size > 1 else 0.0
    contacts = []
    table = [times]
    names = ["time_s"]
    for a, attachment in enumerate(attachments):
        truth = truths[attachment.link]
        error = np.linalg.norm(forces[a] - truth.force_N, axis=1)
        size = np.linalg.norm(truth.force_N, axis=1)
        held = truth.supported if truth.supported is not None else np.ones(times.size, bool)
        held = held & (size > 1.0)
        contacts.append(
            {
                "link": attachment.link,
                "anchors": len(attachment.anchors_m),
                "force_peak_N": float(size.max()),
                "force_error_N": float(np.median(error[size > 1.0]))
                if np.any(size > 1.0)
                else None,
                "supported_hold_s": float(np.sum(held) * period),
                "supported_force_error_share": float(np.median(error[held] / size[held]))
                if held.any()
                else None,
                "supported_force_error_share_p95": float(
                    np.percentile(error[held] / size[held], 95)
                )
                if held.any()
                else None,
            }
        )
        table += [*forces[a].T, *truth.force_N.T]
        names += [f"{attachment.link}_f{x}_N" for x in "xyz"]
        names += [f"{attachment.link}_true_f{x}_N" for x in "xyz"]
        if searched is not None:
            seen, seen_force = _found_on(searched, attachment.link)
            off = np.linalg.norm(seen_force - truth.force_N, axis=1) / np.maximum(size, 1e-9)
            hit = held & seen
            contacts[-1] |= {
                "searched_link_accuracy": float(np.mean(seen[held])) if held.any() else None,
                "searched_force_error_share": float(np.median(off[hit])) if hit.any() else None,
            }
            table += [seen.astype(float), *seen_force.T]
            names += [f"{attachment.link}_searched_found"]
            names += [f"{attachment.link}_searched_f{x}_N" for x in "xyz"]
    table.append(unexpected.astype(float))
    names.append("unexpected_contact")
    search_figures: dict[str, Any] = {}
    if searched is not None:
        declared = {a.link for a in attachments}
        elsewhere = np.array([any(c.link not in declared for c in e.contacts) for e in searched])
        search_figures = {
            "searched_other_contact_s": float(np.sum(elsewhere) * period),
            "searched_other_links": sorted(
                {c.link for e in searched for c in e.contacts if c.link not in declared}
            ),
        }
        table.append(elsewhere.astype(float))
        names.append("searched_other_contact")
    # Whether the points could have been searched for instead (docs/contact.md).
    observability = device_observability(
        robot, attachments, placed, times, [state.q for state in states], weights
    )
    return {
        "attachments": [a.link for a in attachments],
        "contacts": contacts,
        **({"observability": observability} if observability is not None else {}),
        "unexpected_contact_s": float(np.sum(unexpected) * period),
        "longest_unexpected_contact_s": _longest(unexpected) * period,
        **search_figures,
        "columns": names,
        "table": np.column_stack(table),
    }


def _found_on(estimates: list[ContactEstimate], link: str) -> tuple[NDArray[np.bool_], FloatArray]:
    """At each reading, whether the search has a contact on ``link``, and its force [N]."""
    found = np.zeros(len(estimates), dtype=bool)
    forces = np.full((len(estimates), 3), np.nan)
    for k, estimate in enumerate(estimates):
        contact = next((c for c in estimate.contacts if c.link == link), None)
        if contact is not None:
            found[k], forces[k] = True, contact.force_N
    return found, forces


def _longest(flags: NDArray[np.bool_]) -> int:
    """The longest run of consecutive true flags [readings]."""
    longest = run = 0
    for flag in flags.tolist():
        run = run + 1 if flag else 0
        longest = max(longest, run)
    return longest
