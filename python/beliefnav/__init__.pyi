"""Type stubs of beliefnav (the compiled module beliefnav._native)."""

import os
from typing import Any, Dict, List, Literal, Optional, Tuple, Union

StrPath = Union[str, "os.PathLike[str]"]

SCHEMA_VERSION: int
"""The version of schema/grounding.v1.json that `Engine.ground` answers follow."""

class Error(Exception):
    """Any beliefnav failure."""

    message: str
    """What went wrong."""
    help: Optional[str]
    """How to fix it, when known."""
    span: Optional[Tuple[int, int]]
    """`(start, end)` byte offsets into the phrase (ParseError) or the file, when known."""
    code: Optional[str]
    """Stable code, e.g. "beliefnav::map::io"."""

class ParseError(Error):
    """The phrase could not be read; `span` points into it."""

class MapError(Error):
    """The map could not be loaded, or an area id is not on it."""

class RulesError(Error):
    """The rule file could not be loaded; `span` points into it."""

Grounding = Dict[str, Any]
"""`beliefnav eval --format json`: schema_version, input, status ("ok", "ambiguous",
"no_match", "partial"), goal, top, margin, question, unmatched, ignored, unsure, options, typos, steps,
matcher, chain, trace, plan, belief, pose."""

Plan = Dict[str, Any]
"""planner, from, areas (ids, start to goal), waypoints ([x, y] each), length (metres)."""

Diagnostic = Dict[str, Any]
"""severity ("error" | "warning"), code, message, help, span ([start, end] or None), area, file."""

class Engine:
    """A map and a rule set, ready to ground phrases; safe to share between threads."""

    def __init__(
        self,
        rules: StrPath,
        map: StrPath,
        level: Optional[str] = None,
        lang: Optional[str] = None,
        embedder: Literal["lexical", "minilm", "auto"] = "auto",
    ) -> None:
        """Reads the rule file and the map (.ron, .geojson/.json, .osm or an IMDF folder).

        `level`: one level of an IMDF venue, "BUILDING NAME:LEVEL SHORT NAME".
        `lang`: preferred language of IMDF labels and OSM names, e.g. "en".
        `embedder`: "auto" is minilm when the model folder is found, else lexical.
        Raises RulesError, MapError, or Error (the minilm model cannot be opened)."""
    def ground(
        self,
        phrase: str,
        at: Optional[Tuple[float, float, float]] = None,
        from_area: Optional[str] = None,
    ) -> Grounding:
        """Grounds a destination phrase (GIL released). `at` = (x, y, heading_deg) in map
        metres and degrees counter-clockwise from +x. Raises ParseError, MapError."""
    def plan(self, from_area: Optional[str], to_area: str) -> Optional[Plan]:
        """Shortest door path between two area ids (from_area None: the map's start)."""
    def check(self) -> List[Diagnostic]:
        """Validates the rule file and the map, as `beliefnav check` does."""
    def reload(self) -> None:
        """Re-reads the rule file and the map; on failure the old engine stays and the error
        is raised."""
    @property
    def matcher(self) -> Literal["lexical", "minilm"]:
        """The word matcher in use."""
    @property
    def areas(self) -> List[str]:
        """The map's area ids."""
    @property
    def rules_path(self) -> str: ...
    @property
    def map_path(self) -> str: ...

def minilm_available() -> bool:
    """Whether the minilm model folder is there (what embedder="auto" looks for)."""
