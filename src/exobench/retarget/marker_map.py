"""A marker map: how a recording's marker names find their places on the robot.

The synthetic subject's Plug-in-Gait-like set works without a map. Any other set comes with a
small YAML file; each entry names a built-in landmark (one of the robot description's
``landmarks``, by its Plug-in-Gait name) or places the marker itself::

    markers:
      L.ASIS: LASI                      # the recording's L.ASIS is the built-in LASI
      R.ASIS: RASI
      Sacrum: {link: PELVIS_S, offset_m: [-0.12, 0.0, 0.06]}
    ignore: [Ref1, Ref2]                # markers of the recording that are not on the body

Offsets are starting values in the link's frame [m]; the identification moves them. A marker of
the recording that the map neither places nor ignores is an error that names it.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from exobench.errors import MarkerMapError, format_choices
from exobench.io.config_file import StrictConfig, load_config
from exobench.retarget.landmarks import RobotLandmark
from exobench.robot.landmark_placement import LandmarkPlacement


class MarkerMap(StrictConfig):
    """The recording's marker names mapped to robot landmarks.

    Attributes:
        markers: Marker name to a built-in landmark's name or a placement.
        ignore: Markers of the recording to leave out.
    """

    markers: dict[str, str | LandmarkPlacement] = Field(default_factory=dict)
    ignore: tuple[str, ...] = ()

    def landmark(self, marker: str, builtin: dict[str, RobotLandmark]) -> RobotLandmark | None:
        """The landmark of one marker; None when the marker is ignored.

        Args:
            marker: The recording's marker name.
            builtin: The robot's built-in landmarks (`robot_landmarks`).

        Raises:
            MarkerMapError: If the marker is not mapped, or maps to an unknown landmark.
        """
        if marker in self.ignore:
            return None
        entry = self.markers.get(marker)
        if entry is None:
            if not self.markers and marker in builtin:
                return builtin[marker]
            raise MarkerMapError(
                f"marker '{marker}' is not in the marker map",
                hint="map it to a landmark (markers: {NAME: LANDMARK}) or list it under ignore",
            )
        if isinstance(entry, LandmarkPlacement):
            return RobotLandmark(entry.link, entry.offset_m)
        if entry not in builtin:
            raise MarkerMapError(
                f"marker '{marker}' maps to unknown landmark '{entry}'",
                hint=f"landmarks: {format_choices(sorted(builtin))}, or give "
                "{link: ..., offset_m: [x, y, z]}",
            )
        return builtin[entry]

    def landmarks(
        self, markers: tuple[str, ...], builtin: dict[str, RobotLandmark]
    ) -> dict[str, RobotLandmark]:
        """The landmarks of a recording's markers, ignored ones left out, in recording order.

        Args:
            markers: The recording's marker names.
            builtin: The robot's built-in landmarks (`robot_landmarks`).
        """
        placed = {name: self.landmark(name, builtin) for name in markers}
        return {name: landmark for name, landmark in placed.items() if landmark is not None}


def load_marker_map(path: Path | None) -> MarkerMap:
    """The marker map in ``path``; the built-in Plug-in-Gait-like set when None."""
    return MarkerMap() if path is None else load_config(MarkerMap, path)
