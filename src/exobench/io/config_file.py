"""Typed configuration: a strict pydantic base and a YAML loader raising `ConfigError`.

Every experiment is a YAML file validated into a frozen config object. Unknown keys are errors,
so that a misspelt option never silently falls back to a default; so are infinite and NaN
numbers (``.inf`` and ``.nan`` are valid YAML floats, and would become ``nan ± nan`` figures),
keys given twice (YAML takes the last silently), and files that are not UTF-8.
"""

from __future__ import annotations

import copy
from pathlib import Path
from types import UnionType
from typing import Any, TypeVar, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from exobench.errors import ConfigError, repeated_names

ConfigT = TypeVar("ConfigT", bound="StrictConfig")

MAX_SEED = 2**63 - 1
"""The largest seed: one that fits 64 bits, so that every tool reading a config keeps it exact."""


def _is_number_field(annotation: Any) -> bool:
    """Whether a field takes a number (``float``, ``int``, or one of them or None)."""
    options = (
        get_args(annotation) if get_origin(annotation) in (Union, UnionType) else (annotation,)
    )
    return bool not in options and any(option in (float, int) for option in options)


class StrictConfig(BaseModel):
    """Base of every config object: immutable, unknown keys and non-finite numbers rejected.

    A yes/no where a number is due is rejected too (pydantic would read ``true`` as 1).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _no_yes_or_no_for_a_number(cls, data: Any) -> Any:
        if isinstance(data, dict):
            for name, field in cls.model_fields.items():
                value = data.get(field.alias or name)
                if isinstance(value, bool) and _is_number_field(field.annotation):
                    raise ValueError(f"{name}: a number is needed, not {str(value).lower()}")
        return data


def require_unique(names: list[str], what: str) -> None:
    """Raise `ValueError` (a validation error inside a model) if a name repeats.

    Args:
        names: The names, e.g. of a config's trials or conditions.
        what: What they name, for the message ("trial names").
    """
    repeated = repeated_names(names)
    if repeated:
        raise ValueError(f"{what} must be unique; given twice: {', '.join(repeated)}")


class _DuplicateKeyError(Exception):
    """A mapping of a YAML file gives one key twice."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader for which a key given twice in one mapping is an error."""


def _construct_unique_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode) -> Any:
    seen: dict[Any, int] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in seen:
            line = key_node.start_mark.line + 1
            raise _DuplicateKeyError(f"key '{key}' is given twice (lines {seen[key]} and {line})")
        seen[key] = key_node.start_mark.line + 1
    return loader.construct_mapping(node, deep=True)


_UniqueKeyLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_unique_mapping
)


def format_validation_error(error: ValidationError, source: str) -> str:
    """Summarize a pydantic error in one line naming each bad key and why.

    Args:
        error: The validation error.
        source: Where the data came from (a file name or "options").

    Returns:
        A single line such as ``"stand.yaml: sim.physics_dt_s: Input should be greater than 0"``.
    """
    parts = []
    items = error.errors()
    for item in items:
        inside = tuple(item["loc"])
        if item["type"] == "too_short" and any(
            tuple(other["loc"])[: len(inside)] == inside and len(other["loc"]) > len(inside)
            for other in items
        ):
            # A sequence whose bad items were dropped is then "too short": the items' own
            # errors say what is wrong.
            continue
        location = ".".join(str(p) for p in item["loc"])
        message = str(item["msg"]).removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            parts.append(f"unknown key '{location}'")
        else:
            parts.append(f"{location}: {message}" if location else message)
    return f"{source}: " + "; ".join(parts)


def validate_config(model: type[ConfigT], data: dict[str, Any], source: str) -> ConfigT:
    """Validate a plain mapping into ``model``, raising `ConfigError` on any problem.

    Args:
        model: The config class.
        data: The mapping (from YAML or command-line options).
        source: Where the data came from, for the message.

    Returns:
        The validated, frozen config.

    Raises:
        ConfigError: If a key is unknown or a value is invalid.
    """
    try:
        return model.model_validate(data)
    except ValidationError as error:
        raise ConfigError(
            format_validation_error(error, source),
            hint="see `exobench config-schema` for the valid keys and ranges",
        ) from None


def load_yaml_mapping(path: Path) -> dict[str, Any]:
    """Read a YAML file that must hold a mapping.

    Args:
        path: The file.

    Returns:
        The mapping (empty for an empty file).

    Raises:
        ConfigError: If the file is missing, is not valid YAML or is not a mapping.
    """
    if path.is_dir():
        raise ConfigError(f"{path} is a folder, not a config file", hint="give the YAML file")
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}", hint="check the path")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(
            f"{path}: not UTF-8 text (byte {error.start})", hint="save the file as UTF-8"
        ) from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)
    except _DuplicateKeyError as error:
        raise ConfigError(f"{path}: {error}", hint="keep one of them") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}".splitlines()[0]) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: the top level must be a mapping of keys to values")
    return data


def _relative_paths(value: Any, keys: tuple[str | int, ...] = ()) -> list[tuple[Any, ...]]:
    """Where a validated config holds relative paths: the keys leading to each."""
    found: list[tuple[Any, ...]] = []
    if isinstance(value, Path):
        if not value.is_absolute():
            found.append(keys)
    elif isinstance(value, BaseModel):
        for name in type(value).model_fields:
            found += _relative_paths(getattr(value, name), (*keys, name))
    elif isinstance(value, tuple | list):
        for index, item in enumerate(value):
            found += _relative_paths(item, (*keys, index))
    elif isinstance(value, dict):
        for key, item in value.items():
            found += _relative_paths(item, (*keys, key))
    return found


def config_file_data(model: type[ConfigT], path: Path) -> dict[str, Any]:
    """A config file's mapping, validated, its relative paths made relative to the file's folder.

    A config names its files (a URDF, a trajectory) as its author sees them: beside the config,
    wherever the command is run from.

    Raises:
        ConfigError: If the file cannot be read or its content is not a valid config.
    """
    data = load_yaml_mapping(path)
    validated = validate_config(model, copy.deepcopy(data), str(path))
    _make_absolute(data, _relative_paths(validated), path.parent)
    return data


def _make_absolute(data: dict[str, Any], found: list[tuple[Any, ...]], folder: Path) -> None:
    """Put ``folder`` before the relative paths of ``data`` at the keys ``found`` (in place)."""
    for keys in found:
        node: Any = data
        for key in keys[:-1]:
            node = node[key]
        node[keys[-1]] = str(folder / node[keys[-1]])


def absolute_paths(config: ConfigT, folder: Path) -> ConfigT:
    """``config`` with each relative path it holds taken from ``folder``.

    Args:
        config: A validated config.
        folder: The folder its relative paths are relative to.

    Returns:
        The same config where it holds no relative path, else one validated anew.
    """
    found = _relative_paths(config)
    if not found:
        return config
    data = config.model_dump(mode="json")
    _make_absolute(data, found, folder)
    return validate_config(type(config), data, str(folder))


def load_config(model: type[ConfigT], path: Path) -> ConfigT:
    """Load and validate a YAML config file (relative paths: from the file's folder).

    Args:
        model: The config class.
        path: The YAML file.

    Returns:
        The validated config.
    """
    return validate_config(model, config_file_data(model, path), str(path))
