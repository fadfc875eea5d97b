"""beliefnav: ground plain-word destinations on maps of named areas and plan a path there.

>>> import beliefnav
>>> e = beliefnav.Engine("rules/default.ron", "maps/office.ron", embedder="lexical")
>>> g = e.ground("the meeting room near the north exit")
>>> g["status"], g["goal"]["id"]  # doctest: +SKIP

`Engine.ground` returns the same object as `beliefnav eval --format json` (plain dicts and
lists, see schema/grounding.v1.json). Failures raise `beliefnav.Error` subclasses carrying
`message`, `help`, `span` and `code`.
"""

from ._native import (
    SCHEMA_VERSION,
    Engine,
    Error,
    MapError,
    ParseError,
    RulesError,
    minilm_available,
)

__all__ = [
    "SCHEMA_VERSION",
    "Engine",
    "Error",
    "MapError",
    "ParseError",
    "RulesError",
    "minilm_available",
]
