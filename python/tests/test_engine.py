"""beliefnav.Engine on the shipped office map: real answers, the CLI's JSON, plans, checks."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

import beliefnav

PHRASE = "the meeting room near the north exit"


def test_grounds_the_meeting_room_near_the_north_exit(engine):
    g = engine.ground(PHRASE)
    assert g["schema_version"] == beliefnav.SCHEMA_VERSION == 1
    assert g["status"] == "ok"
    # `beliefnav eval rules/default.ron "..." --map maps/office.ron --format json` says 124.
    assert g["goal"]["id"] == "124"
    assert g["goal"]["label"] == "meeting room yosemite (124)"
    assert g["top"][0]["id"] == "124"
    assert g["matcher"] == "lexical"
    assert g["plan"]["areas"][0] == "lobby" and g["plan"]["areas"][-1] == "124"
    assert set(g["pose"]) >= {"x", "y"} or g["pose"]


def test_same_object_as_cli_json(engine, root, rules, office):
    """The package returns exactly what `beliefnav eval --format json` prints."""
    exe = shutil.which("beliefnav")
    if exe is None:
        import os

        target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
        exe = next((str(p) for p in [target / "debug" / "beliefnav", target / "release" / "beliefnav"] if p.exists()), None)
    if exe is None:
        pytest.skip("no beliefnav binary built (cargo build) to compare with")
    out = subprocess.run(
        [exe, "eval", rules, PHRASE, "--map", office, "--format", "json", "--embedder", "lexical"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    assert engine.ground(PHRASE) == json.loads(out)


def test_from_area_and_pose(engine):
    g = engine.ground("room 124", from_area="lobby")
    assert g["goal"]["id"] == "124"
    assert g["plan"]["from"] == "lobby"
    lobby = engine.ground("the lobby")["goal"]["point"]
    g = engine.ground("the meeting room near the north exit", at=(lobby[0], lobby[1], 90.0))
    assert g["goal"]["id"] == "124"


def test_plan(engine):
    p = engine.plan("lobby", "124")
    assert p["areas"][0] == "lobby" and p["areas"][-1] == "124"
    assert p["length"] > 0
    assert p == engine.plan(None, "124")  # the office map starts in the lobby
    assert p == engine.ground(PHRASE)["plan"]


def test_check_shipped_files_is_clean(engine):
    findings = engine.check()
    assert isinstance(findings, list)
    assert [f for f in findings if f["severity"] == "error"] == []


def test_check_reports_a_broken_map(tmp_path, rules, office):
    live = tmp_path / "office.ron"
    shutil.copy(office, live)
    e = beliefnav.Engine(rules, str(live), embedder="lexical")
    # area 124 renamed: its doors name an unknown area, the map no longer loads, and check()
    # (which reads the files again) says why, with a code and a span into the file
    live.write_text(Path(office).read_text().replace('(id: "124"', '(id: "999"', 1))
    with pytest.raises(beliefnav.MapError):
        beliefnav.Engine(rules, str(live), embedder="lexical")
    errors = [f for f in e.check() if f["severity"] == "error"]
    assert errors
    for f in errors:
        assert set(f) == {"severity", "code", "message", "help", "span", "area", "file"}
        assert f["code"].startswith("beliefnav::")
    door = [f for f in errors if f["code"] == "beliefnav::check::unknown_door_area"]
    assert door and "`124`" in door[0]["message"], errors
    assert door[0]["span"] is not None and door[0]["file"].endswith("office.ron")


def test_matcher_and_properties(engine, office):
    assert engine.matcher == "lexical"
    assert "124" in engine.areas
    assert engine.map_path == office
    assert "Engine(" in repr(engine)


def test_bad_embedder_is_a_value_error(rules, office):
    with pytest.raises(ValueError):
        beliefnav.Engine(rules, office, embedder="word2vec")


def test_auto_embedder_says_which(rules, office):
    e = beliefnav.Engine(rules, office, embedder="auto")
    assert e.matcher == ("minilm" if beliefnav.minilm_available() else "lexical")
    assert e.ground(PHRASE)["goal"]["id"] == "124"


@pytest.mark.skipif(not beliefnav.minilm_available(), reason="minilm model folder absent (scripts/fetch-model.sh)")
def test_minilm(rules, office):
    e = beliefnav.Engine(rules, office, embedder="minilm")
    assert e.matcher == "minilm"
    g = e.ground(PHRASE)
    assert g["matcher"] == "minilm"
    assert g["goal"]["id"] == "124"


def test_reload_picks_up_edits_and_keeps_the_old_engine_on_failure(tmp_path, rules, office):
    live = tmp_path / "office.ron"
    shutil.copy(office, live)
    e = beliefnav.Engine(rules, str(live), embedder="lexical")
    before = e.ground("the zanzibar room")
    assert not (before["status"] == "ok" and before["goal"]["id"] == "124")
    live.write_text(Path(office).read_text().replace('name: Some("yosemite")', 'name: Some("zanzibar")'))
    e.reload()
    g = e.ground("the zanzibar room")
    assert g["goal"]["id"] == "124", g
    live.write_text("(areas: [")
    with pytest.raises(beliefnav.MapError):
        e.reload()
    assert e.ground("the zanzibar room")["goal"]["id"] == "124"
