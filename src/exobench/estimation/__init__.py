"""Estimators: plain objects with ``reset`` and ``step`` that see only sensors and the model."""
