"""The simulated world: MuJoCo scene, the plant behind the `Robot` protocol, ground truth."""
