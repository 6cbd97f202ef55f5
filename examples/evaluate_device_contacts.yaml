# The demo's evaluation, and where and how hard the device pushes the robot: after the steps,
# step 1's readings go through the contact estimator's front end (base state, momentum
# observer) with the device's attachments declared (the back frame's anchors on the trunk, each
# cuff's on its thigh); the frame's wrench and the cuffs' forces are solved for, and anything the
# residual leaves would be another contact. With the search on, the whole estimator also runs on
# those readings and finds the links itself (the declaration deciding only what the residual
# cannot tell apart: a cuff's push on its thigh from one on the hip roll's link above it).
# `device_contacts.json` and `.csv` in each condition's folder, the headline in summary.json
# (docs/contact.md).
# exobench evaluate examples/evaluate_device_contacts.yaml --out runs/device_contacts
device_contacts: true
device_contacts_search: true
