"""Which robot an experiment uses."""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, Field, field_validator

from exobench.errors import ConfigError
from exobench.io.config_file import StrictConfig
from exobench.robot.bundled_robots import BUNDLED_ROBOTS, load_robot_description, robot_description
from exobench.robot.description import RobotDescription
from exobench.robot.inertial_error import InertialErrorConfig, with_inertial_errors
from exobench.robot.model import RobotModel, load_robot_model
from exobench.robot.point_mass import PointMass


def wrist_loads(mass_kg: float) -> list[PointMass]:
    """Point masses of ``mass_kg`` at each wrist (none for zero)."""
    if mass_kg == 0.0:
        return []
    return [
        PointMass("load_right_wrist", "right_wrist", mass_kg),
        PointMass("load_left_wrist", "left_wrist", mass_kg),
    ]


class RobotConfig(StrictConfig):
    """The robot of an experiment.

    Attributes:
        name: A bundled robot (`BUNDLED_ROBOTS`: ``jvrc1``, ``talos``, ``g1``); JVRC-1 when
            neither it nor ``description`` is given.
        urdf: A URDF to use instead of the named robot's (its joint groups, frames and soles
            stay the named robot's, so another robot needs a description file).
        description: A YAML robot description (see `RobotDescription`); overrides ``name`` and
            ``urdf``.
        knee_bend_rad: Knee flexion of the standing posture [rad]; the description's when null.
        model_error: How far the controller's model is off the robot's inertial parameters
            (the simulated world always uses the true ones).
    """

    name: str | None = None
    urdf: Path | None = None
    description: Path | None = None
    knee_bend_rad: float | None = Field(default=None, ge=0.0, le=1.5)
    model_error: InertialErrorConfig = InertialErrorConfig()

    @field_validator("name")
    @classmethod
    def _bundled(cls, name: str | None) -> str | None:
        if name is not None and name not in BUNDLED_ROBOTS:
            raise ValueError(
                f"no bundled robot is named '{name}' (choose one of {', '.join(BUNDLED_ROBOTS)}, "
                "or give robot.description)"
            )
        return name

    def load(self, fixed_base: bool, load_kg_per_wrist: float) -> RobotModel:
        """The robot model, with ``load_kg_per_wrist`` at each wrist as point masses."""
        return load_robot_model(
            self.resolve(), fixed_base=fixed_base, point_masses=wrist_loads(load_kg_per_wrist)
        )

    def load_believed(self, fixed_base: bool, load_kg_per_wrist: float) -> RobotModel:
        """The model the controller works with: `load`'s, off by ``model_error``.

        The errors are drawn on the robot's own bodies; the loads it is told of stay exact.
        """
        if not self.model_error.enabled:
            return self.load(fixed_base, load_kg_per_wrist)
        bare = load_robot_model(self.resolve(), fixed_base=fixed_base)
        believed = with_inertial_errors(bare, self.model_error)
        loads = wrist_loads(load_kg_per_wrist)
        return believed.with_point_masses(loads) if loads else believed

    def resolve(self) -> RobotDescription:
        """The robot description this config names."""
        if self.description is not None:
            return load_robot_description(self.description)
        base = robot_description(self.name or "jvrc1")
        if self.urdf is not None:
            return base.model_copy(update={"urdf": self.urdf})
        return base


def robot_choice(value: str) -> RobotConfig:
    """The robot a ``--robot`` option names: a bundled robot's name or a description file.

    Args:
        value: ``jvrc1``, ``talos``, ``g1`` (`BUNDLED_ROBOTS`), or a YAML description's path.

    Raises:
        ConfigError: If it is neither.
    """
    if value in BUNDLED_ROBOTS:
        return RobotConfig(name=value)
    path = Path(value)
    if path.suffix.lower() in (".yaml", ".yml") and path.is_file():
        return RobotConfig(description=path.resolve())
    raise ConfigError(
        f"--robot {value}: neither a bundled robot nor a robot description file",
        hint=f"give one of {', '.join(BUNDLED_ROBOTS)} or an existing .yaml description",
    )


ConfigT = TypeVar("ConfigT", bound=BaseModel)


def with_robot(config: ConfigT, robot: RobotConfig) -> ConfigT:
    """``config`` with every robot it names replaced by ``robot`` (its model error kept).

    A config can hold its robot deep down (a validation's or a campaign's base evaluation):
    every `RobotConfig` in it is replaced, keeping each one's ``knee_bend_rad`` and
    ``model_error``, and the result is validated anew.

    Args:
        config: A validated config.
        robot: The robot to put in (its ``name``, ``urdf`` and ``description`` are used).
    """
    data = config.model_dump(mode="json")
    chosen = {"name": robot.name, "urdf": robot.urdf, "description": robot.description}

    def visit(value: BaseModel, node: Any) -> None:
        for field in type(value).model_fields:
            child = getattr(value, field)
            if isinstance(child, RobotConfig):
                node[field].update(
                    {k: (str(v) if isinstance(v, Path) else v) for k, v in chosen.items()}
                )
            elif isinstance(child, BaseModel) and isinstance(node.get(field), dict):
                visit(child, node[field])
            elif isinstance(child, tuple | list) and isinstance(node.get(field), list):
                for item, item_node in zip(child, node[field], strict=True):
                    if isinstance(item, BaseModel) and isinstance(item_node, dict):
                        visit(item, item_node)

    visit(config, data)
    return type(config).model_validate(data)
