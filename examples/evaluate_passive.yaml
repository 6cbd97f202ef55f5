# Evaluate the passive back-support device. A passive device supports the trunk but does not
# drive the motion, so in step 1 the servos play the built-in lift at its own timing (from 3 s)
# while the device acts; steps 2 and 3 are as for the active device.
duration_s: 18
device:
  type: passive-elastic
step1: playback
conditions:
  - {name: noload, load_kg: 0}
  - {name: 4kg, load_kg: 4}
  - {name: 6kg, load_kg: 6}
