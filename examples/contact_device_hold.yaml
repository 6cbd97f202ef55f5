# Where the worn device pushes the robot, from proprioception alone: JVRC-1 holds the lift's bent
# posture wearing the pneumatic lumbar device, switched on at 1 s; nothing else touches it. The
# estimator (three contacts at once) finds the back frame's push on the trunk and each thigh
# cuff's, against the device's logged strap forces (each link's straps summed). The
# contact-free run the thresholds come from is the same posture without the device. Where the
# device is strapped on (each link's anchors, as it is fitted) is declared to the estimator, so
# that the back frame's wrench and the cuffs' forces are solved for there; the links are still
# the search's (docs/contact.md; without the declaration the vertical forces split wrongly).
# exobench contact examples/contact_device_hold.yaml --out runs/contact_device_hold
duration_s: 4.0
motion: bent
probe: null
declare_device_attachments: true
device:
  type: pneumatic-lumbar
  schedule:
    events:
      - {time_s: 1.0, active: true}
estimator:
  kind: push
  max_contacts: 3
