"""Retargeting (METHOD.md Chapter 4.1; Ayusawa & Yoshida, IEEE T-RO 33(6), 2017).

A human trial's markers in, a robot joint trajectory out: the morphing between the human's body
and the robot's (per-segment scales, marker offsets on the robot's links) is identified jointly
with the motion.
"""
