"""Paths of the shipped rules and maps; tests run from any folder."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def rules():
    return str(ROOT / "rules" / "default.ron")


@pytest.fixture(scope="session")
def office():
    return str(ROOT / "maps" / "office.ron")


@pytest.fixture(scope="session")
def engine(rules, office):
    import beliefnav

    return beliefnav.Engine(rules, office, embedder="lexical")
