"""MuJoCo's step functions, callable from compiled (Numba) code.

The physics loop between two sensor readings runs in machine code (`physics_substeps`): in
Python each physics step paid more for its calls than MuJoCo spent integrating. Numba calls the
same ``libmujoco`` the ``mujoco`` package loaded, by symbol name, on the raw ``mjModel*`` and
``mjData*`` (``MjModel._address``, ``MjData._address``), so the model and data are the bindings'
own and nothing is copied. Symbols bound by name, not by a frozen address, keep the compiled
functions cacheable across processes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import llvmlite.binding as llvm
import mujoco
from numba import types

from exobench.errors import SimulationError


def libmujoco_path() -> Path:
    """The shared library the ``mujoco`` package ships and has loaded.

    Raises:
        SimulationError: If the package holds no MuJoCo library.
    """
    folder = Path(mujoco.__file__).parent
    for pattern in ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll"):
        found = sorted(folder.glob(pattern))
        if found:
            return found[0]
    raise SimulationError(
        f"no MuJoCo shared library in {folder}",
        hint="reinstall the mujoco package (pip install --force-reinstall mujoco)",
    )


# The package has loaded this library already: this makes its symbols visible to Numba's linker.
llvm.load_library_permanently(str(libmujoco_path()))

_STEP_SIGNATURE = types.void(types.voidptr, types.voidptr)

#: ``void mj_step(const mjModel* m, mjData* d)``.
mj_step: Any = types.ExternalFunction("mj_step", _STEP_SIGNATURE)
#: ``void mj_step1(const mjModel* m, mjData* d)``: positions and velocities evaluated.
mj_step1: Any = types.ExternalFunction("mj_step1", _STEP_SIGNATURE)
#: ``void mj_step2(const mjModel* m, mjData* d)``: actuation, acceleration, integration.
mj_step2: Any = types.ExternalFunction("mj_step2", _STEP_SIGNATURE)
#: ``void mj_forward(const mjModel* m, mjData* d)``: every stage and sensor, no integration.
mj_forward: Any = types.ExternalFunction("mj_forward", _STEP_SIGNATURE)
