# The demo's evaluation, and how hard the device pushes the robot where it is strapped: after
# the steps, step 1's readings go through the contact estimator's front end (base state,
# momentum observer) with the device's attachments declared (the back frame's anchors on the
# trunk, each cuff's on its thigh); the frame's wrench and the cuffs' forces are solved for, and
# anything the residual leaves would be another contact. `device_contacts.json` and `.csv` in
# each condition's folder, the headline in summary.json (docs/contact.md).
# exobench evaluate examples/evaluate_device_contacts.yaml --out runs/device_contacts
device_contacts: true
