"""Warnings about recordings that read, but not quite as their headers promise."""

from __future__ import annotations


class DataFileWarning(UserWarning):
    """A recording reads but disagrees with its header (fewer frames than declared, ...)."""
