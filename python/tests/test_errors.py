"""Failures are beliefnav exceptions with message, help, span and code."""

import pytest

import beliefnav


def test_exception_hierarchy():
    for cls in (beliefnav.ParseError, beliefnav.MapError, beliefnav.RulesError):
        assert issubclass(cls, beliefnav.Error)
    assert issubclass(beliefnav.Error, Exception)
    assert beliefnav.ParseError.__module__ == "beliefnav"


def test_bad_phrase_is_a_parse_error_with_span(engine):
    phrase = "between " * 40 + "the kitchen"
    with pytest.raises(beliefnav.ParseError) as info:
        engine.ground(phrase)
    err = info.value
    assert "40 relation words" in err.message
    assert str(err) == err.message
    assert err.help and "max_relations" in err.help
    assert err.code == "beliefnav::parse"
    start, end = err.span
    assert 0 <= start <= end <= len(phrase.encode())


def test_a_phrase_cut_short_is_answered_and_asks(engine):
    g = engine.ground("the room next to")
    assert g["status"] != "ok"
    assert any(i["text"] == "next to" for i in g["ignored"])


def test_missing_map_is_a_map_error(rules, tmp_path):
    with pytest.raises(beliefnav.MapError) as info:
        beliefnav.Engine(rules, str(tmp_path / "nowhere.ron"), embedder="lexical")
    assert "nowhere.ron" in info.value.message
    assert info.value.code == "beliefnav::map::io"
    assert info.value.help


def test_malformed_map_is_a_map_error_with_span(rules, tmp_path):
    bad = tmp_path / "bad.ron"
    bad.write_text("(areas: [(id: 12, polygon: )])")
    with pytest.raises(beliefnav.MapError) as info:
        beliefnav.Engine(rules, str(bad), embedder="lexical")
    assert info.value.span is not None


def test_malformed_rules_is_a_rules_error_with_span(office, tmp_path):
    bad = tmp_path / "rules.ron"
    bad.write_text("(vocabulary: (politeness: [\"please\",, ]))")
    with pytest.raises(beliefnav.RulesError) as info:
        beliefnav.Engine(str(bad), office, embedder="lexical")
    err = info.value
    assert err.code == "beliefnav::rules::syntax"
    assert err.span is not None
    assert isinstance(err, beliefnav.Error)


def test_missing_rules_is_a_rules_error(office, tmp_path):
    with pytest.raises(beliefnav.RulesError):
        beliefnav.Engine(str(tmp_path / "none.ron"), office, embedder="lexical")


def test_unknown_area_ids_are_map_errors(engine):
    with pytest.raises(beliefnav.MapError) as info:
        engine.ground("room 124", from_area="no-such-area")
    assert "no-such-area" in info.value.message
    with pytest.raises(beliefnav.MapError):
        engine.plan("lobby", "no-such-area")


def test_bad_pose_is_a_value_error(engine):
    with pytest.raises(ValueError):
        engine.ground("room 124", at=(float("nan"), 0.0, 0.0))
    with pytest.raises((TypeError, ValueError)):
        engine.ground("room 124", at=(1.0, 2.0))


def test_many_odd_inputs_never_crash(engine):
    for phrase in ["", " ", "\x00", "🙂" * 50, "room " * 500, "the the the", "next to next to"]:
        try:
            g = engine.ground(phrase)
            assert g["status"] in {"ok", "ambiguous", "no_match", "partial"}
        except beliefnav.ParseError as err:
            assert err.message
