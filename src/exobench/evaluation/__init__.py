"""Chapter 6: evaluating a device — run with it, replay without it, subtract, report."""
