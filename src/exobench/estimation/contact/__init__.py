"""Contact estimation (METHOD.md Chapter 3): the base state, the momentum observer, detection."""
