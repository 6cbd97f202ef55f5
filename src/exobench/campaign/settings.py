"""`apply_setting`: one value put at a dotted path of a config's plain data.

A campaign's axes name what they change as a path into the evaluation config, the way its YAML
is written: ``sim.noise.seed``, ``device``, ``conditions.0.load_kg`` (a list's item by its
index). The value replaces what is there (a mapping is not merged into the one it replaces), so
that ``device: {type: passive-elastic}`` is the passive device with its own defaults, not the
pneumatic one's settings under another type.
"""

from __future__ import annotations

import copy
import re
from typing import Any

PATH_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*(\.([A-Za-z_][A-Za-z0-9_]*|[0-9]+))*$"
"""A dotted path: names, and list indices, separated by dots."""


def apply_setting(data: dict[str, Any], path: str, value: Any) -> None:
    """Put ``value`` at ``path`` of ``data`` (in place).

    Args:
        data: A config's plain data (``model_dump(mode="json")``), changed in place.
        path: Where, as `PATH_PATTERN` (``sim.noise.seed``).
        value: What (plain YAML data; copied).

    Raises:
        ValueError: If the path is malformed, runs through something that is neither a mapping
            nor a list, or names a list item that does not exist. A key a mapping lacks is
            added: whether the config knows it is for its validation to say.
    """
    if not re.match(PATH_PATTERN, path):
        raise ValueError(f"{path!r} is not a dotted path (names and list indices: a.b.0.c)")
    keys = path.split(".")
    node: Any = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[:depth]) or "the config"
        if isinstance(node, dict):
            if key.isdigit():
                raise ValueError(f"{path}: {where} is a mapping, not a list (no item {key})")
            if last:
                node[key] = copy.deepcopy(value)
                return
            if key not in node or node[key] is None:
                node[key] = {}
            node = node[key]
        elif isinstance(node, list):
            if not key.isdigit():
                raise ValueError(f"{path}: {where} is a list; {key!r} is not an item index")
            index = int(key)
            if index >= len(node):
                raise ValueError(f"{path}: {where} has {len(node)} items, no item {index}")
            if last:
                node[index] = copy.deepcopy(value)
                return
            node = node[index]
        else:
            raise ValueError(f"{path}: {where} is a single value ({node!r}), it has no {key!r}")
