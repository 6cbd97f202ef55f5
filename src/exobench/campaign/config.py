"""`CampaignConfig`: a base evaluation and the axes along which a campaign varies it.

An axis has a name (a column of ``results.parquet``) and levels. A level is either a plain value
put at the axis's ``path`` (``sim.noise.seed: 3``), ``{label, value}`` for a value that is no
short name of its own (a mapping), or ``{label, set: {path: value, ...}}`` for a level that
changes several settings at once (the passive device is evaluated with step 1 played back). The
campaign is every combination of the axes' levels (``grid``), or the combinations listed in
``points``. Axes marked ``replicate`` (seeds, subjects) are what the report's spread is taken
over; the others are the factors compared.
"""

from __future__ import annotations

import copy
import itertools
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import Field, field_validator, model_validator

from exobench.campaign.columns import TABLE_COLUMNS
from exobench.campaign.point import CampaignPoint, point_id
from exobench.campaign.settings import PATH_PATTERN, apply_setting
from exobench.errors import ConfigError
from exobench.evaluation.config import EvaluationConfig
from exobench.io.config_file import StrictConfig, absolute_paths, require_unique, validate_config

LABEL_PATTERN = r"^[A-Za-z0-9_.+-]{1,40}$"
"""A level's label: short, and safe in a file name and a table."""


@dataclass(frozen=True)
class AxisLevel:
    """One level of an axis, normalized.

    Attributes:
        label: Its short name.
        settings: The dotted paths it sets and their values.
        column: What ``results.parquet`` holds for it: a plain level's value (a number, a
            string or a yes/no); else the label, as a number where it reads as one (``"4"``).
    """

    label: str
    settings: dict[str, Any]
    column: Any


def _is_scalar(value: Any) -> bool:
    return isinstance(value, bool | int | float | str)


def _number_or_text(label: Any) -> Any:
    """A ``{label, set}`` level's column: the label as a number where it reads as one."""
    try:
        number = float(label)
    except (TypeError, ValueError):
        return label
    return number if math.isfinite(number) else label


def _scalar_label(value: Any) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)


class CampaignAxis(StrictConfig):
    """One axis of a campaign.

    Attributes:
        name: Its name: a column of the results (letters, digits, ``_``).
        path: The setting its plain levels change (``sim.noise.seed``); not needed when every
            level is ``{label, set}``.
        values: The levels: plain values (numbers, strings, yes/no), ``{label, value}``, or
            ``{label, set: {path: value}}``.
        replicate: The report's spread is taken over this axis (seeds, subjects) rather than
            comparing its levels.
    """

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]{0,39}$")
    path: str | None = Field(default=None, pattern=PATH_PATTERN)
    values: tuple[Any, ...] = Field(min_length=1)
    replicate: bool = False

    @field_validator("name")
    @classmethod
    def _not_a_result_column(cls, name: str) -> str:
        if name in TABLE_COLUMNS:
            raise ValueError(f"{name!r} is a column of the results already; name the axis else")
        return name

    @model_validator(mode="after")
    def _levels_valid(self) -> CampaignAxis:
        require_unique([level.label for level in self.levels()], f"labels of axis {self.name}")
        return self

    def levels(self) -> list[AxisLevel]:
        """The levels, normalized (raises `ValueError` on a malformed one)."""
        return [self._level(value) for value in self.values]

    def _level(self, value: Any) -> AxisLevel:
        column: Any = None
        if isinstance(value, dict) and "set" in value:
            if set(value) != {"label", "set"} or not isinstance(value["set"], dict):
                raise ValueError(
                    f"axis {self.name}: a level with 'set' has exactly 'label' and 'set' "
                    f"(a mapping of paths to values), not {sorted(value)}"
                )
            settings = value["set"]
            if not settings:
                raise ValueError(f"axis {self.name}: level {value['label']!r} sets nothing")
            for path in settings:
                if not isinstance(path, str) or not re.match(PATH_PATTERN, path):
                    raise ValueError(f"axis {self.name}: {path!r} is not a dotted path")
            label = value["label"]
        else:
            if self.path is None:
                raise ValueError(
                    f"axis {self.name}: plain levels need the axis's 'path' (the setting they "
                    "change), or give each level as {label, set: {path: value}}"
                )
            if isinstance(value, dict):
                if set(value) != {"label", "value"}:
                    raise ValueError(
                        f"axis {self.name}: a mapping level is {{label, value}} or "
                        f"{{label, set}}, not {sorted(value)}"
                    )
                label, settings = value["label"], {self.path: value["value"]}
            elif _is_scalar(value):
                if isinstance(value, float) and not math.isfinite(value):
                    raise ValueError(f"axis {self.name}: {value} is not a finite number")
                label, settings, column = _scalar_label(value), {self.path: value}, value
            else:
                raise ValueError(
                    f"axis {self.name}: a level that is a list or null needs a label: "
                    "{label, value}"
                )
        # A label written as a number (`label: 4`) is the same label as "4".
        if isinstance(label, int | float) and not isinstance(label, bool):
            label = _scalar_label(label)
        if not isinstance(label, str) or not re.match(LABEL_PATTERN, label):
            raise ValueError(
                f"axis {self.name}: label {label!r} must be 1-40 letters, digits or _.+- "
                "(give a long or spaced value as {label, value})"
            )
        if column is None:
            column = _number_or_text(label)
        return AxisLevel(label=label, settings=dict(settings), column=column)


class CampaignConfig(StrictConfig):
    """A campaign: a base evaluation varied along axes.

    Attributes:
        name: The campaign's title in its report.
        base: The evaluation every point starts from.
        axes: What is varied.
        points: The combinations to run, each naming every axis's level by its label (null:
            the full grid of all combinations).
        point_reports: Whether every point's run directory gets its HTML report (its figures
            take a few seconds per condition; ``exobench report`` builds one later).
    """

    name: str = Field(default="campaign", min_length=1, max_length=120)
    base: EvaluationConfig = Field(default_factory=EvaluationConfig)
    axes: tuple[CampaignAxis, ...] = Field(min_length=1)
    points: tuple[dict[str, Any], ...] | None = Field(default=None, min_length=1)
    point_reports: bool = True

    @model_validator(mode="after")
    def _points_name_levels(self) -> CampaignConfig:
        require_unique([axis.name for axis in self.axes], "axis names")
        for combination in self.points or ():
            self._levels_of(combination)
        return self

    def _levels_of(self, combination: dict[str, Any]) -> dict[str, AxisLevel]:
        names = [axis.name for axis in self.axes]
        if set(combination) != set(names):
            missing = sorted(set(names) - set(combination))
            unknown = sorted(set(combination) - set(names))
            raise ValueError(
                f"point {combination}: name every axis once"
                + (f"; missing {missing}" if missing else "")
                + (f"; no axis {unknown}" if unknown else "")
            )
        chosen = {}
        for axis in self.axes:
            wanted = _scalar_label(combination[axis.name])
            levels = {level.label: level for level in axis.levels()}
            if wanted not in levels:
                raise ValueError(
                    f"point {combination}: axis {axis.name} has no level {wanted!r} "
                    f"(its labels: {', '.join(levels)})"
                )
            chosen[axis.name] = levels[wanted]
        return chosen

    def combinations(self) -> list[dict[str, AxisLevel]]:
        """Every combination of levels to run, in order (the grid's or the list's)."""
        if self.points is not None:
            return [self._levels_of(combination) for combination in self.points]
        grids = [axis.levels() for axis in self.axes]
        return [
            {axis.name: level for axis, level in zip(self.axes, chosen, strict=True)}
            for chosen in itertools.product(*grids)
        ]

    @property
    def replicate_axes(self) -> list[str]:
        """The axes the spread is taken over."""
        return [axis.name for axis in self.axes if axis.replicate]

    @property
    def factor_axes(self) -> list[str]:
        """The axes whose levels are compared."""
        return [axis.name for axis in self.axes if not axis.replicate]


def resolve_points(config: CampaignConfig, folder: Path | None = None) -> list[CampaignPoint]:
    """Every point of a campaign with its validated evaluation config and its id.

    Args:
        config: The campaign.
        folder: Where relative paths in the axes' values are taken from (the campaign file's
            folder; None: the current folder).

    Returns:
        The points, in the campaign's order. Two combinations that give the same evaluation
        (an axis that changes nothing for a device, say) share one id and so one run.

    Raises:
        ConfigError: If a combination's settings do not make a valid evaluation config.
    """
    base = config.base.model_dump(mode="json")
    points = []
    for index, levels in enumerate(config.combinations()):
        data = copy.deepcopy(base)
        where = ", ".join(f"{name}={level.label}" for name, level in levels.items())
        try:
            for level in levels.values():
                for path, value in level.settings.items():
                    apply_setting(data, path, value)
        except ValueError as error:
            raise ConfigError(
                f"campaign point {index} ({where}): {error}",
                hint="check the axes' paths against `exobench config-schema evaluate`",
            ) from None
        evaluation = validate_config(EvaluationConfig, data, f"campaign point {index} ({where})")
        if folder is not None:
            evaluation = absolute_paths(evaluation, folder)
        points.append(
            CampaignPoint(
                index=index,
                id=point_id(evaluation),
                labels={name: level.label for name, level in levels.items()},
                columns={name: level.column for name, level in levels.items()},
                config=evaluation,
            )
        )
    return points
