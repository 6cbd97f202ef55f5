"""`device_observability` on a synthetic hold: the lumbar device's anchors on JVRC-1's bent
posture, its forces given; only the supported readings are judged, two devices on one link are
one wrench, and without a supported reading there is nothing to say."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from exobench.estimation.contact.attachment_forces import DeclaredAttachment
from exobench.experiments.contact_run import ProbeTruth, _bent
from exobench.experiments.device_observability import device_observability

TRUNK = ((-0.095, -0.12, 0.32), (-0.095, 0.12, 0.32), (-0.095, 0.0, 0.08))
CUFF = ((0.085, 0.0, -0.2),)


def _hold(jvrc, readings=10):
    q = _bent(jvrc).initial_q
    data = jvrc.create_data()
    pin.framesForwardKinematics(jvrc.pinocchio, data, q)
    supported = np.arange(readings) >= 4
    truths = []
    for link, anchors in (("WAIST_R_S", TRUNK), ("R_HIP_Y_S", CUFF), ("L_HIP_Y_S", CUFF)):
        placement = data.oMf[jvrc.frame_id(link)]
        point = placement.act(np.mean(anchors, axis=0))
        push = -130.0 * placement.rotation[:, 0] if link != "WAIST_R_S" else [220.0, 0.0, 99.0]
        truths.append(
            ProbeTruth(
                f"device_{link}",
                link,
                np.tile(push, (readings, 1)),
                np.tile(point, (readings, 1)),
                supported,
            )
        )
    attachments = [
        DeclaredAttachment(link="WAIST_R_S", anchors_m=TRUNK),
        DeclaredAttachment(link="R_HIP_Y_S", anchors_m=CUFF),
        DeclaredAttachment(link="L_HIP_Y_S", anchors_m=CUFF),
    ]
    times = 0.005 * np.arange(readings)
    return attachments, truths, times, [q] * readings


def test_the_declared_anchors_are_seen_and_the_searched_points_leave_one_blind_direction(jvrc):
    attachments, truths, times, configurations = _hold(jvrc)
    seen = device_observability(jvrc, attachments, truths, times, configurations)
    assert seen is not None
    # The six supported readings, the middle one's figures reported.
    assert seen["readings_judged"] == 6
    assert seen["reading_time_s"] == times[7]
    assert seen["declared"]["rank"] == 12 and seen["declared"]["observable_share"] == 1.0
    searched = seen["points_searched"]
    assert (searched["unknowns"], searched["rank"], searched["observable_share"]) == (16, 15, 0.0)


def test_two_devices_on_one_link_are_one_wrench_there(jvrc):
    attachments, truths, times, configurations = _hold(jvrc)
    # A second device's cuff on the right thigh: that link is then held through two anchors.
    extra = ProbeTruth(
        "other", "R_HIP_Y_S", truths[1].force_N, truths[1].point_m, truths[1].supported
    )
    merged = [
        attachments[0],
        DeclaredAttachment(link="R_HIP_Y_S", anchors_m=(*CUFF, (0.085, 0.0, -0.1))),
        attachments[2],
    ]
    seen = device_observability(jvrc, merged, [*truths, extra], times, configurations)
    assert seen is not None
    # The right thigh's wrench (6) takes its point's search away: 6 + 6 + 5 unknowns.
    assert seen["declared"]["unknowns"] == 15
    assert seen["points_searched"]["unknowns"] == 17


def test_nothing_is_said_without_a_supported_reading(jvrc):
    attachments, truths, times, configurations = _hold(jvrc)
    never = [
        ProbeTruth(t.name, t.link, t.force_N, t.point_m, np.zeros(times.size, bool)) for t in truths
    ]
    assert device_observability(jvrc, attachments, never, times, configurations) is None
    probes = [ProbeTruth(t.name, t.link, t.force_N, t.point_m, None) for t in truths]
    assert device_observability(jvrc, attachments, probes, times, configurations) is None
