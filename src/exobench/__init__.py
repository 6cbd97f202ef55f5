"""exobench: a humanoid robot as a human body simulator for evaluating wearable assistive devices.

The data flow follows ``DESIGN.md``: ``robot`` (what the controller knows), ``sim`` (the world),
``control`` and ``estimation`` (plain objects with ``reset``/``step``), ``experiments`` (runs),
``io`` (files and run directories).
"""

from exobench.errors import ExobenchError

__version__ = "0.1.0"

__all__ = ["ExobenchError", "__version__"]
