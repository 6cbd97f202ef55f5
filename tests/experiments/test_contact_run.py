"""`exobench contact`: the thesis's elbow pull run end to end, its figures against the truth."""

import json
from pathlib import Path

import pytest

from exobench.cli import main
from tests.rendering import check_snapshot


@pytest.mark.slow
def test_the_thesis_elbow_pull_is_detected_measured_and_located(tmp_path):
    out = tmp_path / "contact"
    assert main(["contact", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["fell"]
    assert summary["link"] == "L_ELBOW_P_S"
    assert summary["contacts"][0]["truth_link"] == "L_ELBOW_P_S"
    # Measured: 15 ms, 0.2 N, 99 %, 1.7 mm, no false detection (docs/contact.md).
    assert summary["detection_latency_s"] <= 0.02
    assert summary["force_error_N"] < 0.5
    assert summary["link_accuracy"] >= 0.95
    assert summary["point_error_median_m"] < 0.005
    assert summary["false_positive_s"] == 0.0
    for name in ("config.yaml", "contact.csv", "thresholds.csv", "force.png", "where.png"):
        assert (out / name).is_file(), name
    # The resolved config runs again.
    again = tmp_path / "again"
    assert main(["contact", str(out / "config.yaml"), "--out", str(again), "--quiet"]) == 0
    assert json.loads((again / "summary.json").read_text()) == summary


@pytest.mark.slow
def test_the_thesis_elbow_pull_under_friction_and_torque_noise_meets_the_issues_bounds(tmp_path):
    """Issue 15's bounds: detected within 20 ms, force within 1 N, the elbow (not the shoulder)
    for 95 % of the contact, the point within 1 cm (median)."""
    out = tmp_path / "hrp4"
    config = "examples/contact_left_elbow_hrp4.yaml"
    assert main(["contact", config, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["detection_latency_s"] <= 0.02
    assert summary["force_error_N"] <= 1.0
    assert summary["link_accuracy"] >= 0.95
    assert summary["point_error_median_m"] <= 0.01
    assert summary["false_positive_s"] == 0.0
    # The friction raised the thresholds: the elbow's own is above its 1 N·m.
    thresholds = (out / "thresholds.csv").read_text().splitlines()
    elbow = next(line for line in thresholds if line.startswith("L_ELBOW_P,"))
    assert float(elbow.split(",")[1]) > 1.0


def test_a_bad_contact_config_is_one_line_and_writes_nothing(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text("probe: {link: L_ELBOW_P_S, profile: []}\n", encoding="utf-8")
    out = tmp_path / "never"
    assert main(["contact", str(config), "--out", str(out)]) == 2
    assert not out.exists()
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1 and "profile" in error[0]
    config.write_text("force_min_N: 50\nforce_max_N: 10\n", encoding="utf-8")
    assert main(["contact-sweep", str(config), "--out", str(out)]) == 2
    assert not out.exists()
    assert "force_min_N" in capsys.readouterr().err
    assert main(["contact-sweep", "--count", "0", "--out", str(out)]) == 2
    assert not out.exists()
    capsys.readouterr()
    config.write_text("sim: {fixed_base: true}\n", encoding="utf-8")
    assert main(["contact", str(config), "--out", str(out)]) == 2
    assert not out.exists()
    assert "standing on its soles" in capsys.readouterr().err


@pytest.mark.parametrize(
    "name",
    [
        "contact_left_elbow",
        "contact_left_elbow_hrp4",
        "contact_right_elbow_moving",
        "contact_trunk_push",
        "contact_three_pushes",
        "contact_lift_push",
        "contact_device_hold",
        "contact_device_lift",
    ],
)
def test_the_shipped_scenarios_touch_their_links_surface(jvrc, name):
    """Each example's probes act at a point of their link's surface (within 1 mm of the mesh)."""
    import numpy as np

    from exobench.estimation.contact.contact_point import LinkMeshes
    from exobench.experiments.contact_run import ContactScenarioConfig
    from exobench.io.config_file import load_config

    config = load_config(ContactScenarioConfig, Path("examples") / f"{name}.yaml")
    for probe in config.all_probes:
        frame = jvrc.pinocchio.frames[jvrc.frame_id(probe.link)]
        mesh = LinkMeshes(jvrc).joint_mesh(int(frame.parentJoint))
        point = frame.placement.act(np.asarray(probe.point_in_link_m))
        _, distance, _ = mesh.nearest.on_surface(point[None])
        assert distance[0] < 1e-3, probe.name


@pytest.mark.slow
def test_three_pushes_at_once_are_told_apart(tmp_path):
    """Issue 15: three simultaneous contacts, links right >= 90 %, point median <= 3 cm."""
    out = tmp_path / "three"
    assert (
        main(["contact", "examples/contact_three_pushes.yaml", "--out", str(out), "--quiet"]) == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["fell"]
    assert [c["truth_link"] for c in summary["contacts"]] == [
        "WAIST_R_S",
        "L_HIP_Y_S",
        "R_ELBOW_P_S",
    ]
    # Measured: links right 99-100 %, points 16, 14 and 3 mm, forces 2.2, 2.4 and 0.2 N off.
    for contact in summary["contacts"]:
        assert contact["link_accuracy"] >= 0.95, contact
        assert contact["point_error_median_m"] <= 0.03, contact
        assert contact["force_error_N"] <= 3.0, contact
    assert summary["false_positive_s"] == 0.0
    check_snapshot(out / "render.png", summary["render"])
    header = (out / "contact.csv").read_text().splitlines()[0].split(",")
    for name in ("trunk", "thigh", "forearm"):
        assert f"{name}_true_point_x_m" in header and f"{name}_point_x_m" in header


@pytest.mark.slow
def test_a_push_during_the_lift_is_found_and_the_untouched_lift_is_not(tmp_path):
    """Issue 15: a contact during motion; the contact-free lift detects nothing."""
    out = tmp_path / "lift"
    assert main(["contact", "examples/contact_lift_push.yaml", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["motion"] == "lift" and not summary["fell"]
    # Measured: 15 ms, 1.0 N, 99 %, 4.5 mm, no false detection.
    assert summary["detection_latency_s"] <= 0.02
    assert summary["force_error_N"] <= 2.0
    assert summary["link_accuracy"] >= 0.95
    assert summary["point_error_median_m"] <= 0.01
    # Before the push and after its release the robot lifts untouched.
    assert summary["false_positive_s"] == 0.0


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            "probe: {link: L_ELBOW_P_S, profile: [{time_s: 0, force_N: 1}]}\n"
            "probes: [{link: R_ELBOW_P_S, profile: [{time_s: 0, force_N: 1}]}]\n",
            ["probe or probes"],
        ),
        (
            "probes: [{link: R_ELBOW_P_S, profile: [{time_s: 0, force_N: 1}]},"
            " {link: L_ELBOW_P_S, profile: [{time_s: 0, force_N: 1}]}]\n",
            ["names must differ"],
        ),
        (
            "probe: {link: L_ELBOW_P_S, direction_in: link, turn_deg_per_s: 10,"
            " profile: [{time_s: 0, force_N: 1}]}\n",
            ["turn_deg_per_s"],
        ),
        ("motion: walk\n", ["motion"]),
        ("probe: null\n", ["nothing touches the robot"]),
        ("estimator: {max_contacts: 9}\n", ["max_contacts"]),
        ("declare_device_attachments: true\n", ["declare_device_attachments", "device"]),
        (
            "estimator:\n  max_contacts: 1\n  attachments:\n"
            "    - {link: WAIST_R_S, anchors_m: [[0, 0, 0]]}\n",
            ["attachments", "max_contacts"],
        ),
        (
            "estimator:\n  max_contacts: 3\n  attachments:\n"
            "    - {link: WAIST_R_S, anchors_m: [[0, 0, 0]]}\n"
            "    - {link: WAIST_R_S, anchors_m: [[0, 0, 0.1]]}\n",
            ["once"],
        ),
        (
            "estimator:\n  max_contacts: 3\n  attachments:\n"
            "    - {link: WAIST_R_S, anchors_m: []}\n",
            ["anchors_m"],
        ),
    ],
    ids=[
        "probe-and-probes",
        "same-names",
        "turning-link-direction",
        "motion",
        "nothing-touches",
        "max-contacts",
        "declared-without-device",
        "attachments-one-contact",
        "attachment-twice",
        "attachment-no-anchor",
    ],
)
def test_a_bad_multi_contact_config_is_one_line(tmp_path, capsys, text, words):
    config = tmp_path / "bad.yaml"
    config.write_text(text, encoding="utf-8")
    out = tmp_path / "never"
    assert main(["contact", str(config), "--out", str(out)]) == 2
    assert not out.exists()
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) == 1
    for word in words:
        assert word in error[0], error[0]


@pytest.mark.slow
def test_a_seeded_sweep_of_random_pushes_is_estimated_and_reproducible(tmp_path):
    out = tmp_path / "sweep"
    assert main(["contact-sweep", "--count", "4", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["count"] == 4 and len(summary["contacts"]) == 4
    assert summary["motion"] == "stand" and summary["contacts_at_once"] == 1
    assert summary["point_error_median_m"] < 0.01
    assert summary["force_error_median_N"] < 1.0
    table = (out / "contacts.csv").read_text().splitlines()
    assert len(table) == 5 and table[0].endswith(",links_found")
    # Each push's row names the links the estimate put it on.
    assert all(row.split(",")[-1] for row in table[1:]), table
    again = tmp_path / "again"
    assert main(["contact-sweep", "--count", "4", "--out", str(again), "--quiet"]) == 0
    assert json.loads((again / "summary.json").read_text()) == summary


@pytest.mark.slow
def test_a_contact_free_stance_under_friction_and_noise_is_never_detected():
    """Issue 15: contact-free runs give no false detection longer than 10 ms."""
    import numpy as np

    from exobench.estimation.contact.contact_estimator import ContactEstimator
    from exobench.experiments.contact_monitor import ContactMonitor
    from exobench.experiments.contact_run import ContactScenarioConfig, contact_thresholds
    from exobench.experiments.scenario import Scenario, hold_posture, run_scenario
    from exobench.io.config_file import load_config
    from exobench.robot.standing_posture import solve_standing_posture

    config = load_config(ContactScenarioConfig, Path("examples/contact_left_elbow_hrp4.yaml"))
    robot, thresholds, detector = contact_thresholds(config)
    assert detector == config.estimator.detector  # JVRC-1 settles below its thresholds
    # Another noise draw than the thresholds' own, and longer.
    sim = config.sim.model_copy(update={"noise": config.sim.noise.model_copy(update={"seed": 7})})
    scenario = Scenario.assemble(
        config.robot, sim, 0.0, None, 4.0, lambda r: hold_posture(solve_standing_posture(r))
    )
    monitor = ContactMonitor(ContactEstimator(robot, thresholds, config.estimator))
    run_scenario(scenario, (monitor,), show_progress=False)
    detected = np.array([e.in_contact for e in monitor.estimates])
    assert detected.size > 700 and not detected.any()


@pytest.mark.slow
def test_a_sweep_of_three_pushes_at_once_during_the_lift_runs_and_repeats(tmp_path):
    config = tmp_path / "sweep.yaml"
    config.write_text(
        "count: 1\ncontacts_at_once: 3\nforce_max_N: 30\nscenario: {motion: lift}\n",
        encoding="utf-8",
    )
    out = tmp_path / "sweep"
    assert main(["contact-sweep", str(config), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["motion"] == "lift" and summary["contacts_at_once"] == 3
    assert summary["count"] == 3
    rows = (out / "contacts.csv").read_text().splitlines()
    assert len(rows) == 4 and all(row.startswith("0,") for row in rows[1:])
    assert summary["link_accuracy"] is not None and summary["point_error_median_m"] is not None
    again = tmp_path / "again"
    assert main(["contact-sweep", str(config), "--out", str(again), "--quiet"]) == 0
    assert json.loads((again / "summary.json").read_text()) == summary


def test_a_sweeps_pushes_at_once_are_on_different_limbs(jvrc):
    from exobench.estimation.contact.contact_point import LinkMeshes
    from exobench.estimation.contact.multi_contact import candidate_links, limb_of_links
    from exobench.experiments.contact_sweep import ContactSweepConfig, random_pushes

    meshes = LinkMeshes(jvrc)
    limb_of = limb_of_links(jvrc, candidate_links(jvrc, meshes))
    assert limb_of["L_ELBOW_Y_S"] == "left_arm" and limb_of["WAIST_R_S"] == "torso"
    assert limb_of[jvrc.description.frames["pelvis"]] == "torso"

    cases = random_pushes(jvrc, meshes, ContactSweepConfig(count=20, contacts_at_once=3))
    assert len(cases) == 20
    for probes in cases:
        assert len({limb_of[p.link] for p in probes}) == 3, [p.link for p in probes]
        assert [p.name for p in probes] == ["probe1", "probe2", "probe3"]
        starts = [p.profile[1].time_s for p in probes]
        assert starts == sorted(starts) and len(set(starts)) == 3


def test_the_three_pushes_example_is_the_benchs_scenario():
    from exobench.experiments.contact_run import THREE_PUSHES, ContactScenarioConfig
    from exobench.io.config_file import load_config

    config = load_config(ContactScenarioConfig, Path("examples/contact_three_pushes.yaml"))
    assert config.probes == THREE_PUSHES
    assert config.estimator.max_contacts == 3 and config.duration_s == 3.8


@pytest.mark.slow
def test_where_the_worn_device_pushes_is_estimated_against_its_straps(tmp_path):
    """Issue 15 item 4: the device's back frame and cuffs, from proprioception alone."""
    out = tmp_path / "device"
    config = "examples/contact_device_hold.yaml"
    assert main(["contact", config, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["fell"]
    contacts = {c["truth_link"]: c for c in summary["contacts"]}
    assert set(contacts) == {"WAIST_R_S", "R_HIP_Y_S", "L_HIP_Y_S"}
    # Measured: the trunk found 99.8 % of the time, the cuffs' pushes (through the hips' yaw
    # axes, which the hip roll's links explain nearly as well) on the thighs 80-81 %
    # (docs/contact.md).
    assert contacts["WAIST_R_S"]["link_accuracy"] >= 0.95
    assert contacts["R_HIP_Y_S"]["link_accuracy"] >= 0.7
    assert contacts["L_HIP_Y_S"]["link_accuracy"] >= 0.7
    # Issue 15: the links found during >= 90 % of the supported hold (the pressure at 90 % of
    # its target and above: 2.08 s of the 3 s switched on; measured 100 % on all three), the
    # net force on each within 10 % of the truth (measured 0.2-0.5 %: the attachments are
    # declared, the frame's a wrench).
    for contact in contacts.values():
        assert contact["supported_hold_s"] > 1.5, contact
        assert contact["supported_link_accuracy"] >= 0.9, contact
        assert contact["supported_force_error_share"] <= 0.1, contact
        assert contact["point_declared"] and contact["point_error_median_m"] is None, contact
    header = (out / "contact.csv").read_text().splitlines()[0].split(",")
    assert "device_WAIST_R_S_true_force_x_N" in header
    # Why the points are declared: with them, the 12 unknowns are all seen on the 15 loaded
    # rows; with the cuffs' points searched, 16 unknowns leave one blind direction, a vertical
    # force moved between trunk and thighs (tests/estimation/test_contact_observability.py).
    seen = summary["device_observability"]
    assert seen["declared"]["rank"] == 12 and seen["declared"]["observable_share"] == 1.0
    searched = seen["points_searched"]
    assert (searched["unknowns"], searched["rank"], searched["loaded_rows"]) == (16, 15, 15)
    assert searched["observable_share"] == 0.0
    (blind,) = searched["unobservable"]
    assert blind["WAIST_R_S Fz"] > 0.5 and blind["R_HIP_Y_S Fz"] < -0.3


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["g1", "talos"])
def test_the_worn_devices_links_are_found_on_other_humanoids(tmp_path, robot):
    """The device hold on G1 and Talos: before `assign_attachments` G1's cuffs were found on
    the pelvis and the hips' pitch and roll links (0 %, 776-960 % off), Talos's back frame on
    its head (0 %, 394 % off)."""
    out = tmp_path / robot
    config = "examples/contact_device_hold.yaml"
    assert main(["contact", config, "--robot", robot, "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["fell"] and summary["false_positive_s"] <= 0.01
    # Measured: 100 % of the supported hold on every link, 0.3-0.7 % off.
    for contact in summary["contacts"]:
        assert contact["supported_link_accuracy"] >= 0.9, contact
        assert contact["supported_force_error_share"] <= 0.1, contact


@pytest.mark.slow
def test_where_the_worn_device_pushes_during_the_lift_is_found_by_the_search(tmp_path):
    """Issue 15 item 4 in motion: the cuffs' pushes, which the moving hips' rows put on the hip
    rolls' links, found on the thighs once the declaration decides what the residual cannot."""
    out = tmp_path / "device_lift"
    assert main(["contact", "examples/contact_device_lift.yaml", "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["fell"] and summary["false_positive_s"] <= 0.01
    # Measured: 100 % of the 4.58 s supported hold on all three links, the forces 1.4-2 % off
    # (before `assign_attachments`: the cuffs 6 % and 53 % right, 458 % and 8 % off).
    for contact in summary["contacts"]:
        assert contact["supported_hold_s"] > 4.0, contact
        assert contact["supported_link_accuracy"] >= 0.9, contact
        assert contact["supported_force_error_share"] <= 0.1, contact


@pytest.mark.slow
@pytest.mark.parametrize(
    ("drives", "remove_acceleration"),
    [(True, True), (False, True), (True, False)],
    ids=["as-built", "rigid-bodies-only", "accelerometer-as-read"],
)
def test_the_untouched_lift_leaves_no_residual_once_drives_and_base_acceleration_are_known(
    drives, remove_acceleration, monkeypatch
):
    """The observer's model includes the drives' armature and viscous friction (the world's
    joints have 0.1 kg·m² and 0.5 N·m·s/rad), and the base state takes its own acceleration
    out of the accelerometer. Over the untouched lift (measured): every joint's largest
    residual under 0.1 N·m, the thresholds all at their 0.15 N·m floor (with the rigid bodies
    alone the waist, hips and shoulders read 0.16-0.26 N·m); the base force's largest 0.59 N
    (0.98 N with the accelerometer as read: the lift tilts the attitude by 0.09°)."""
    from exobench.estimation.contact.joint_drives import JointDrives
    from exobench.experiments import contact_run
    from exobench.experiments.contact_run import ContactScenarioConfig

    if not drives:
        monkeypatch.setattr(
            contact_run, "nominal_joint_drives", lambda robot, sim: JointDrives.none(robot.n_joints)
        )
    config = ContactScenarioConfig.model_validate(
        {
            "motion": "lift",
            "duration_s": 2.6,
            "estimator": {
                "kind": "push",
                # Low enough that the contact-free base force raises it (`calibrated_detector`):
                # on_N is then 1.5 times the run's largest base force.
                "detector": {"on_N": 0.3, "off_N": 0.15},
                "base_state": {"remove_acceleration": remove_acceleration},
            },
        }
    )
    robot, thresholds, detector = contact_run.contact_thresholds(config)
    floor = config.estimator.threshold_floor_Nm
    largest_base_force = detector.on_N / config.estimator.threshold_margin
    if drives:
        assert thresholds.max() == pytest.approx(floor), dict(
            zip(robot.joint_names, thresholds, strict=True)
        )
    else:
        assert thresholds.max() > 1.5 * floor
    if remove_acceleration:
        assert largest_base_force < 0.7
    else:
        assert largest_base_force > 0.85


def test_a_sweep_draws_only_pushes_a_probe_can_reach(jvrc):
    """Every push's line reaches its point from outside, through no body (a third of the raw
    draws on JVRC-1 would pass through a neighbour first: the waist's yaw link, the hips')."""
    import numpy as np
    import pinocchio as pin

    from exobench.estimation.contact.contact_point import LinkMeshes
    from exobench.experiments.contact_run import start_configuration
    from exobench.experiments.contact_sweep import (
        ContactSweepConfig,
        approach_is_clear,
        random_pushes,
    )

    meshes = LinkMeshes(jvrc)
    config = ContactSweepConfig(count=40)
    q = start_configuration(config.scenario, jvrc)
    data = jvrc.create_data()
    pin.framesForwardKinematics(jvrc.pinocchio, data, q)
    cases = random_pushes(jvrc, meshes, config, q)
    assert random_pushes(jvrc, meshes, config, q) == cases  # from the seed
    links = set()
    for (probe,) in cases:
        placement = data.oMf[jvrc.frame_id(probe.link)]
        point = placement.act(np.array(probe.point_in_link_m))
        direction = placement.rotation @ np.array(probe.direction)
        assert approach_is_clear(meshes, data, point, direction), probe.link
        links.add(probe.link)
    assert len(links) > 10
    # A point inside the pelvis is reached by no probe.
    pelvis = data.oMi[1].translation
    assert not approach_is_clear(meshes, data, pelvis, np.array([1.0, 0.0, 0.0]))
