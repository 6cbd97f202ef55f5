"""Point masses attached to links: loads held at the wrists, a device's mass on the trunk."""

from __future__ import annotations

from dataclasses import dataclass

from exobench.errors import InvalidParameterError

POINT_MASS_RADIUS_M = 0.01
"""A point mass is modelled as a solid sphere of this radius [m] in both Pinocchio and MuJoCo.

MuJoCo rejects moving bodies with zero inertia; giving both models the same tiny sphere keeps
their dynamics identical while the inertia stays negligible (2/5 m r² = 8e-5 kg·m² for 2 kg).
"""


@dataclass(frozen=True)
class PointMass:
    """A mass rigidly attached to a link or frame.

    Attributes:
        name: Unique name (becomes a Pinocchio frame and a MuJoCo body).
        frame: The link or frame it is attached to.
        mass_kg: Its mass [kg].
        offset_m: Its position in that frame [m].
    """

    name: str
    frame: str
    mass_kg: float
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not self.mass_kg >= 0.0:
            raise InvalidParameterError(
                f"point mass '{self.name}' has mass {self.mass_kg} kg",
                hint="a mass must be zero or positive [kg]",
            )

    @property
    def sphere_inertia_kgm2(self) -> float:
        """Principal moment of inertia of the sphere that models the point [kg·m²]."""
        return 0.4 * self.mass_kg * POINT_MASS_RADIUS_M**2
