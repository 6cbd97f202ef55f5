"""A marker map: how a recording's marker names find their places on the robot.

The synthetic subject's Plug-in-Gait-like set works without a map. Any other set comes with a
small YAML file; each entry names a built-in landmark (one of `JVRC1_LANDMARKS`, by its
Plug-in-Gait name) or places the marker itself::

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
from exobench.retarget.landmarks import JVRC1_LANDMARKS, RobotLandmark


class LandmarkPlacement(StrictConfig):
    """A marker placed by hand on a robot link.

    Attributes:
        link: The robot link frame.
        offset_m: Starting position in that frame [m].
    """

    link: str
    offset_m: tuple[float, float, float]


class MarkerMap(StrictConfig):
    """The recording's marker names mapped to robot landmarks.

    Attributes:
        markers: Marker name to a built-in landmark's name or a placement.
        ignore: Markers of the recording to leave out.
    """

    markers: dict[str, str | LandmarkPlacement] = Field(default_factory=dict)
    ignore: tuple[str, ...] = ()

    def landmark(self, marker: str) -> RobotLandmark | None:
        """The landmark of one marker; None when the marker is ignored.

        Raises:
            MarkerMapError: If the marker is not mapped, or maps to an unknown landmark.
        """
        if marker in self.ignore:
            return None
        entry = self.markers.get(marker)
        if entry is None:
            if not self.markers and marker in JVRC1_LANDMARKS:
                return JVRC1_LANDMARKS[marker]
            raise MarkerMapError(
                f"marker '{marker}' is not in the marker map",
                hint="map it to a landmark (markers: {NAME: LANDMARK}) or list it under ignore",
            )
        if isinstance(entry, LandmarkPlacement):
            return RobotLandmark(entry.link, entry.offset_m)
        if entry not in JVRC1_LANDMARKS:
            raise MarkerMapError(
                f"marker '{marker}' maps to unknown landmark '{entry}'",
                hint=f"landmarks: {format_choices(sorted(JVRC1_LANDMARKS))}, or give "
                "{link: ..., offset_m: [x, y, z]}",
            )
        return JVRC1_LANDMARKS[entry]

    def landmarks(self, markers: tuple[str, ...]) -> dict[str, RobotLandmark]:
        """The landmarks of a recording's markers, ignored ones left out, in recording order."""
        placed = {name: self.landmark(name) for name in markers}
        return {name: landmark for name, landmark in placed.items() if landmark is not None}


def load_marker_map(path: Path | None) -> MarkerMap:
    """The marker map in ``path``; the built-in Plug-in-Gait-like set when None."""
    return MarkerMap() if path is None else load_config(MarkerMap, path)
