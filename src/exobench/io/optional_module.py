"""`import_optional`: a module of an extra, or one line saying how to install it."""

from __future__ import annotations

import importlib
from typing import Any

from exobench.errors import OptionalDependencyError


def import_optional(name: str, message: str, hint: str) -> Any:
    """The module ``name``.

    Args:
        name: The module to import (``ray``).
        message: What is missing, for the error (``campaigns run on Ray, which is not
            installed``).
        hint: How to install it (``pip install 'exobench[ray]'``).

    Raises:
        OptionalDependencyError: If it cannot be imported.
    """
    try:
        return importlib.import_module(name)
    except ImportError:
        raise OptionalDependencyError(message, hint=hint) from None
