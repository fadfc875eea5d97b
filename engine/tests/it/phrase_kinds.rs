//! Phrase-level kind matching (engine/src/kinds.rs) with the real all-MiniLM-L6-v2 model (no
//! mock): run `scripts/fetch-model.sh` once before these tests. The phrases are our own, not
//! those of the bench sets.
#![cfg(feature = "minilm")]

use std::path::Path;

use beliefnav_engine::map::Map;
use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::rules::{Calibration, Rules};
use beliefnav_engine::{Engine, MatcherChoice};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rule_text() -> String {
    std::fs::read_to_string(format!("{ROOT}/rules/default.ron")).unwrap()
}

/// An engine with the model on a map of the repository (`maps/FILE`).
fn on_map(file: &str, rules: impl Into<std::sync::Arc<Rules>>, cache: &Path) -> Engine {
    let rules = rules.into();
    let map = Map::load(format!("{ROOT}/maps/{file}").as_ref(), &rules.file.map).unwrap();
    let choice = MatcherChoice::MiniLm {
        model_dir: None,
        cache_dir: Some(cache.to_path_buf()),
    };
    Engine::build(map, rules, choice)
        .unwrap_or_else(|e| panic!("{e}: run scripts/fetch-model.sh first ({e:?})"))
}

fn spine(rules: impl Into<std::sync::Arc<Rules>>, cache: &Path) -> Engine {
    on_map("spine.geojson", rules, cache)
}

fn default_spine(cache: &Path) -> Engine {
    spine(crate::common::rules(), cache)
}

/// The label of the kind of area `id` on the engine's map.
fn kind_of(e: &Engine, id: &str) -> String {
    let a = &e.map.areas[e.map.index_of(id).unwrap()];
    a.subcategory.clone().unwrap_or_else(|| a.category.clone())
}

fn phrase_note(g: &Grounding) -> Option<&str> {
    g.trace
        .iter()
        .filter_map(|t| t.note.as_deref())
        .find(|n| n.starts_with("phrase `"))
}

#[test]
fn own_paraphrases_find_their_kind_on_the_spine_map() {
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let lexical = {
        let rules = crate::common::rules();
        let map = Map::load(
            format!("{ROOT}/maps/spine.geojson").as_ref(),
            &rules.file.map,
        )
        .unwrap();
        Engine::new(map, rules)
    };
    let sure = e
        .rules
        .file
        .kinds
        .calibration(e.matcher.model())
        .ok_similarity;
    for (phrase, kind) in [
        ("the scanning machine", "print station"),
        ("the supply locker", "storage"),
        ("the machine room with the blinking lights", "server room"),
    ] {
        // Without the phrase match no word of these names a kind of the map.
        let before = lexical.ground(phrase).unwrap();
        assert_ne!(before.status, Status::Ok, "{phrase}: {before:?}");
        let g = e.ground(phrase).unwrap();
        let goal = g.goal.as_ref().unwrap_or_else(|| panic!("{phrase}: {g:?}"));
        assert_eq!(kind_of(&e, &goal.id), kind, "{phrase}: {:?}", g.trace);
        // The words the phrase explained are used: nothing is reported as not understood.
        assert!(g.ignored.is_empty() && g.unmatched.is_empty(), "{phrase}");
        // `ok` exactly when the reading is sure: else the answer asks, naming the reading.
        let cosine = reading(&g, kind).0;
        if cosine >= sure {
            assert_eq!(g.status, Status::Ok, "{phrase}: {:?}", g.unsure);
            assert!(g.unsure.is_empty(), "{phrase}");
        } else {
            assert_ne!(g.status, Status::Ok, "{phrase}");
            assert_eq!(g.unsure.len(), 1, "{phrase}: {:?}", g.unsure);
            assert_eq!(g.unsure[0].read_as, kind);
        }
    }
}

/// The cosine and probability of the phrase match that read `kind`, from its trace note
/// ("phrase `...` read as the kind `K` (cosine C, p P, margin ...").
fn reading(g: &Grounding, kind: &str) -> (f64, f64) {
    let note = phrase_note(g).unwrap_or_else(|| panic!("no phrase match: {:?}", g.trace));
    let after = note
        .split_once(&format!("read as the kind `{kind}` (cosine "))
        .unwrap_or_else(|| panic!("not read as `{kind}`: {note}"))
        .1;
    let number = |t: &str| -> f64 {
        let end = t.find([',', ')']).unwrap_or(t.len());
        t[..end].parse().unwrap_or_else(|_| panic!("{note}"))
    };
    let p = after.split_once(", p ").map(|x| x.1).unwrap_or_default();
    (number(after), number(p))
}

/// The shipped rules with the all-MiniLM-L6-v2 entry of `kinds.models` replaced by `entry`
/// (the six numbers, in RON), or removed when `entry` is empty.
fn with_minilm_entry(entry: &str) -> Rules {
    let text = rule_text();
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("\"all-MiniLM-L6-v2\": ("))
        .expect("rules/default.ron calibrates all-MiniLM-L6-v2");
    let new = if entry.is_empty() {
        String::new()
    } else {
        format!("            \"all-MiniLM-L6-v2\": ({entry}),")
    };
    Rules::from_str(&text.replacen(line, &new, 1), "calibrated.ron").unwrap()
}

/// The shipped entry with the `ok` gates at `ok_probability` and `ok_similarity`.
fn ok_gates(ok_probability: f64, ok_similarity: f64) -> String {
    format!(
        "temperature: 0.092, min_probability: 0.2, min_margin: 0.1, min_similarity: 0.35, \
         ok_probability: {ok_probability:?}, ok_similarity: {ok_similarity:?}"
    )
}

#[test]
fn a_reading_under_the_ok_cosine_or_probability_asks_instead_of_answering_ok() {
    let phrase = "the machine room with the blinking lights";
    let cache = tempfile::tempdir().unwrap();
    let open = spine(with_minilm_entry(&ok_gates(0.0, -1.0)), cache.path());
    let g = open.ground(phrase).unwrap();
    assert_eq!(g.status, Status::Ok, "{:?}", g.trace);
    let goal = g.goal.clone().unwrap().id;
    let (cosine, p) = reading(&g, "server room");
    for (gates, sure) in [
        (ok_gates(0.0, cosine - 0.005), true),
        (ok_gates(0.0, cosine + 0.005), false),
        (ok_gates(p - 0.005, -1.0), true),
        (ok_gates(p + 0.005, -1.0), false),
    ] {
        let e = spine(with_minilm_entry(&gates), cache.path());
        let g = e.ground(phrase).unwrap();
        // The gates change the status, never the ranking: the goal is the same best guess.
        assert_eq!(g.goal.as_ref().unwrap().id, goal, "{gates}");
        if sure {
            assert_eq!(g.status, Status::Ok, "{gates}: {:?}", g.unsure);
            assert!(g.unsure.is_empty() && g.question.is_none(), "{gates}");
            continue;
        }
        assert_eq!(g.status, Status::Partial, "{gates}: {:?}", g.trace);
        assert_eq!(g.unsure.len(), 1, "{gates}");
        let u = &g.unsure[0];
        assert_eq!(
            (u.text.as_str(), u.read_as.as_str()),
            (phrase, "server room")
        );
        assert!(
            (u.cosine - cosine).abs() < 1e-3 && (u.p - p).abs() < 1e-3,
            "{u:?}"
        );
        let q = g.question.as_deref().unwrap_or_default();
        assert!(
            q.starts_with(&format!(
                "I read `{phrase}` as `server room` but am not sure; is it"
            )),
            "{q}"
        );
        assert!(
            phrase_note(&g).unwrap().contains("not sure enough"),
            "{:?}",
            g.trace
        );
        assert!(
            g.ignored.is_empty(),
            "a reading not sure is used, not ignored"
        );
    }
}

#[test]
fn a_model_without_calibration_never_answers_ok_on_a_reading() {
    // The section's own numbers apply to a model without an entry: its readings are best
    // guesses (the section's decision gates), and `ok` needs cosine 1.
    let cache = tempfile::tempdir().unwrap();
    let e = spine(with_minilm_entry(""), cache.path());
    assert!(e.rules.file.kinds.models.is_empty());
    let g = e
        .ground("the machine room with the blinking lights")
        .unwrap();
    assert_eq!(kind_of(&e, &g.goal.as_ref().unwrap().id), "server room");
    assert_eq!(g.status, Status::Partial, "{:?}", g.trace);
    assert_eq!(g.unsure.len(), 1);
    // The shipped rules calibrate the installed model (its name carries " (int8)" or not).
    let shipped = default_spine(cache.path());
    let model = shipped.matcher.model().expect("a sentence model");
    assert!(model.starts_with("all-MiniLM-L6-v2"), "{model}");
    let c = shipped.rules.file.kinds.calibration(Some(model));
    assert_eq!(c, shipped.rules.file.kinds.models["all-MiniLM-L6-v2"]);
}

#[test]
fn a_phrase_of_generic_words_is_a_guess_never_sure() {
    // Every gate open: only the words can make the reading unsure.
    let cache = tempfile::tempdir().unwrap();
    let e = spine(
        with_minilm_entry(
            "temperature: 0.092, min_probability: 0.0, min_margin: 0.0, min_similarity: -1.0, \
             ok_probability: 0.0, ok_similarity: -1.0",
        ),
        cache.path(),
    );
    let g = e.ground("the space").unwrap();
    assert_ne!(g.status, Status::Ok, "{:?}", g.trace);
    assert_eq!(g.unsure.len(), 1, "{:?}", g.trace);
    assert!(
        phrase_note(&g).unwrap().contains("its words are generic"),
        "{:?}",
        g.trace
    );
    // A content word with it is read as surely as the gates allow (here through the kitchen's
    // contents list, eval/contents.rs).
    let g = e.ground("the spot with the microwaves").unwrap();
    assert!(g.unsure.is_empty(), "{:?}", g.unsure);
    assert_eq!(kind_of(&e, &g.goal.as_ref().unwrap().id), "kitchen");
}

#[test]
fn a_kind_the_rules_know_and_the_map_lacks_is_read_but_never_sure() {
    // Every gate open, as above. hq has no team room; "crew room" is one (RON synonyms).
    let cache = tempfile::tempdir().unwrap();
    let e = on_map(
        "hq.geojson",
        with_minilm_entry(
            "temperature: 0.092, min_probability: 0.0, min_margin: 0.0, min_similarity: -1.0, \
             ok_probability: 0.0, ok_similarity: -1.0",
        ),
        cache.path(),
    );
    let g = e.ground("the crew room").unwrap();
    assert!(
        phrase_note(&g).is_some_and(|n| n.contains("read as the kind")),
        "the phrase is read: {:?}",
        g.trace
    );
    assert_ne!(g.status, Status::Ok, "{:?}", g.trace);
    assert_eq!(g.unsure.len(), 1, "{:?}", g.trace);
}

#[test]
fn a_reading_of_the_kind_the_head_already_names_explains_no_other_word() {
    // On this floor "room" names the kind `room` (and rooms of other kinds): a phrase reading
    // of "room glorp" as `room` says nothing of "glorp", which stays not understood.
    let cache = tempfile::tempdir().unwrap();
    let rules = crate::common::rules();
    let map = Map::load_level(
        format!("{ROOT}/maps/tud-apb.osm").as_ref(),
        Some("1"),
        &rules.file.map,
    )
    .unwrap();
    let choice = MatcherChoice::MiniLm {
        model_dir: None,
        cache_dir: Some(cache.path().to_path_buf()),
    };
    let e = Engine::build(map, rules, choice).unwrap();
    let g = e.ground("the room glorp").unwrap();
    let note = phrase_note(&g).unwrap_or_else(|| panic!("{:?}", g.trace));
    assert!(note.contains("already name"), "{note}");
    assert_eq!(g.unmatched, ["glorp"], "{:?}", g.trace);
    assert_ne!(g.status, Status::Ok);
    assert!(g.unsure.is_empty(), "not read, so not a doubt either");
}

#[test]
fn the_trace_names_the_kind_with_its_similarity_and_margin() {
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let g = e
        .ground("the machine room with the blinking lights")
        .unwrap();
    let note = phrase_note(&g).unwrap_or_else(|| panic!("{:?}", g.trace));
    assert!(
        note.contains("read as the kind `server room`")
            && note.contains("cosine 0.")
            && note.contains("margin 0."),
        "{note}"
    );
    // The phrase is one entry of the precise step's words, its best kinds with their cosines.
    let w = g
        .trace
        .iter()
        .flat_map(|t| &t.words)
        .find(|w| w.word == "machine room with the blinking lights")
        .unwrap_or_else(|| panic!("{:?}", g.trace));
    assert_eq!(w.matched[0].0, "server room");
    assert!(
        w.matched[0].1 > w.matched[1].1 && w.matched[0].1 < 1.0,
        "{w:?}"
    );
    assert!(w.weight > 0.0);
    // The unknown relation "with ..." was read into the phrase: its step says so.
    let with = g
        .trace
        .iter()
        .find(|t| t.chain.text == "with the blinking lights")
        .unwrap_or_else(|| panic!("{:?}", g.trace));
    assert!(
        with.note.as_deref().unwrap_or("").contains("one phrase"),
        "{with:?}"
    );
}

#[test]
fn an_unclear_phrase_keeps_its_words_unmatched_and_names_the_nearest_kinds() {
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let g = e.ground("the purple quantum banana").unwrap();
    assert_eq!(g.status, Status::NoMatch, "{g:?}");
    assert!(!g.unmatched.is_empty());
    let w = g
        .trace
        .iter()
        .flat_map(|t| &t.words)
        .find(|w| w.word == "purple quantum banana")
        .unwrap_or_else(|| panic!("{:?}", g.trace));
    assert_eq!(w.weight, 0.0, "an undecided phrase weighs nothing");
    assert_eq!(w.matched.len(), 4, "the nearest kinds are named: {w:?}");
    // ...and the question names the three closest, so the user can pick one.
    let q = g.question.as_deref().unwrap_or("");
    let closest: Vec<String> = w
        .matched
        .iter()
        .take(3)
        .map(|m| format!("`{}`", m.0))
        .collect();
    assert!(
        q.contains(&format!(
            "closest kinds of place here: {}",
            closest.join(", ")
        )),
        "{q}"
    );
}

#[test]
fn the_decision_is_a_softmax_ranking_with_a_margin() {
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let all: Vec<usize> = (0..e.kinds.kinds.len()).collect();
    let p = e.rules.file.kinds.calibration(e.matcher.model());
    let rank = |among: &[usize], params: &Calibration| {
        e.kinds
            .rank("the photocopier", among, e.matcher.as_ref(), params)
            .unwrap()
    };
    let m = rank(&all, &p);
    let total: f64 = m.ranked.iter().map(|r| r.2).sum();
    assert!((total - 1.0).abs() < 1e-9, "{m:?}");
    assert!(m.ranked.windows(2).all(|w| w[0].2 >= w[1].2), "{m:?}");
    assert_eq!(e.kinds.kinds[m.ranked[0].0].label, "print station");
    assert!((m.margin - (m.ranked[0].2 - m.ranked[1].2)).abs() < 1e-12);
    assert!(m.decided, "{m:?}");
    // The same cosines, judged with a margin above the one found: not decided, so not sure.
    let strict = Calibration {
        min_margin: (m.margin + 0.01).min(1.0),
        ok_similarity: -1.0,
        ..p
    };
    let m2 = rank(&all, &strict);
    assert_eq!(m2.ranked[0].1, m.ranked[0].1);
    assert!(!m2.decided && !m2.sure, "{m2:?}");
    // Decided and sure are two gates: a cosine floor for `ok` above the first kind's.
    let doubtful = Calibration {
        ok_similarity: m.ranked[0].1 + 0.01,
        ..p
    };
    let m5 = rank(&all, &doubtful);
    assert!(m5.decided && !m5.sure, "{m5:?}");
    // A higher temperature flattens the softmax: the first kind's probability drops.
    let warm = Calibration {
        temperature: p.temperature * 4.0,
        ..p
    };
    let m3 = rank(&all, &warm);
    assert!(m3.ranked[0].2 < m.ranked[0].2, "{m3:?} vs {m:?}");
    // Ranking only among some kinds renormalises over those.
    let two: Vec<usize> = m.ranked.iter().skip(1).take(2).map(|r| r.0).collect();
    let m4 = rank(&two, &p);
    assert_eq!(m4.ranked.len(), 2);
    assert!(m4.ranked.iter().all(|r| two.contains(&r.0)));
}

#[test]
fn glosses_edited_in_a_rule_file_change_the_answer_without_recompiling() {
    let text = rule_text();
    let printer = r#""printer": "a shared printer and photocopier for printing, copying and scanning documents","#;
    let storage =
        r#""storage": "a room for keeping supplies, boxes, spare equipment and material","#;
    assert!(
        text.contains(printer) && text.contains(storage),
        "glosses moved"
    );
    // The photocopier now lives in the storage room, by the rule author's word (and copiers
    // are no longer a word for the print station).
    let copiers = r#""copier", "copy room", "#;
    // (nor are the other words for a copier)
    let photocopiers = r#"
         "copier room", "photocopier", "photocopy room", "printing room", "copy centre", "copy center""#;
    assert!(
        text.contains(copiers) && text.contains(photocopiers),
        "printer synonyms moved"
    );
    // The storage room's description is its gloss and its first synonyms only.
    let stores = r#", "supply closet", "supply cupboard", "cleaner's cupboard",
         "cleaning cupboard""#;
    assert!(text.contains(stores), "storage synonyms moved");
    let edited = text
        .replace(printer, r#""printer": "a toner cartridge","#)
        .replace(copiers, "")
        .replace(photocopiers, "")
        .replace(stores, "")
        .replace(
            storage,
            r#""storage": "the photocopier room, with the photocopiers and the copying machines","#,
        );
    // (nor is the print station's contents list, which reads the word lexically)
    let listed = r#""copier", "photocopier", "scanner", "#;
    assert!(text.contains(listed), "printer contents moved");
    let edited = edited.replace(listed, r#""scanner", "#);
    let cache = tempfile::tempdir().unwrap();
    let before = default_spine(cache.path())
        .ground("the photocopier")
        .unwrap();
    let after = spine(
        Rules::from_str(&edited, "edited.ron").unwrap(),
        cache.path(),
    )
    .ground("the photocopier")
    .unwrap();
    assert_eq!(before.goal.unwrap().id, "213", "print station");
    assert_eq!(
        after.goal.as_ref().map(|g| g.id.as_str()),
        Some("106"),
        "{after:?}"
    );
    // The description says where the gloss went.
    let e = spine(
        Rules::from_str(&edited, "edited.ron").unwrap(),
        cache.path(),
    );
    let storage = e.kinds.kinds.iter().find(|k| k.label == "storage").unwrap();
    assert!(
        storage.description.starts_with("storage (")
            && storage.description.ends_with(
                ": the photocopier room, with the photocopiers and the copying machines"
            ),
        "{}",
        storage.description
    );
}

#[test]
fn a_rule_file_without_kinds_loads_and_bad_values_point_at_the_field() {
    let text = rule_text();
    let start = text.find("    // ── kinds:").expect("kinds section");
    let end = start + text[start..].find("\n    ),\n").unwrap() + "\n    ),\n".len();
    let older = format!("{}{}", &text[..start], &text[end..]);
    let rules = Rules::from_str(&older, "older.ron").unwrap();
    assert!(rules.file.kinds.glosses.is_empty());
    let bad = text.replacen("        temperature: 0.05,", "        temperature: 0.0,", 1);
    assert_ne!(bad, text);
    let err = Rules::from_str(&bad, "bad.ron").err().unwrap();
    assert!(err.to_string().contains("kinds.temperature"), "{err}");
    for share in ["0.0", "1.5", "NaN"] {
        let bad = text.replacen(
            "runner_up_share: 0.25,",
            &format!("runner_up_share: {share},"),
            1,
        );
        assert_ne!(bad, text);
        let err = Rules::from_str(&bad, "bad.ron").err().unwrap();
        assert!(err.to_string().contains("kinds.runner_up_share"), "{err}");
    }
}

#[test]
fn kind_descriptions_are_embedded_once_through_the_disk_cache() {
    let cache = tempfile::tempdir().unwrap();
    let files = || std::fs::read_dir(cache.path()).unwrap().count();
    let first = default_spine(cache.path());
    let map_files = files();
    // An exact kind word needs no phrase: nothing more is embedded, the kinds stay unread.
    first.ground("the kitchen").unwrap();
    assert_eq!(first.matcher.embed_stats().words_embedded, 0);
    assert_eq!(files(), map_files);
    first
        .ground("the locker toward the spare supplies")
        .unwrap();
    let kinds = first.kinds.kinds.len();
    let sent_first = first.matcher.embed_stats().words_embedded;
    assert_eq!(
        files(),
        map_files + 1,
        "one cache file for the kind descriptions"
    );
    // A second engine on the same map and rules finds them on disk: only the query is embedded.
    let second = default_spine(cache.path());
    second
        .ground("the locker toward the spare supplies")
        .unwrap();
    let sent_second = second.matcher.embed_stats().words_embedded;
    assert_eq!(
        sent_first - sent_second,
        kinds,
        "{sent_first} vs {sent_second}"
    );
    assert_eq!(files(), map_files + 1);
}

#[test]
fn a_relation_to_the_whole_map_says_nothing_of_the_kind() {
    // "through the middle of the building" says where, not what: embedded with the head it
    // pulled "the main drag" to the exits, whose gloss mentions the building.
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let g = e
        .ground("the main drag that runs east-west through the middle of the building")
        .unwrap();
    let note = phrase_note(&g).unwrap_or_default();
    assert!(!note.contains("building"), "{note}");
    assert!(
        !(g.status == Status::Ok && kind_of(&e, &g.goal.as_ref().unwrap().id) == "exit"),
        "{:?} {:?}",
        g.status,
        g.top
    );
    // A relation to a real place still joins the phrase: "the spot toward the microwaves".
    let g = e.ground("the spot toward the microwaves").unwrap();
    let note = phrase_note(&g).unwrap_or_default();
    assert!(note.contains("microwaves"), "{note}");
}

#[test]
fn a_clause_read_with_the_head_stops_where_its_relations_begin() {
    // "with the purple glitter" is no contents list's: it joins the head's phrase for the model,
    // but "next to whitney" after it is the head's relation, not words of the phrase.
    let cache = tempfile::tempdir().unwrap();
    let e = default_spine(cache.path());
    let g = e
        .ground("the space with the purple glitter next to whitney")
        .unwrap();
    let read: Vec<&str> = g
        .trace
        .iter()
        .flat_map(|t| &t.words)
        .map(|w| w.word.as_str())
        .filter(|w| w.contains("glitter"))
        .collect();
    assert!(
        !read.is_empty() && read.iter().all(|w| !w.contains("whitney")),
        "{read:?}"
    );
    assert!(
        g.chain.iter().any(|c| c.rule.contains("next to")),
        "{:?}",
        g.chain
    );
}

#[test]
fn runner_up_kinds_share_a_decided_reading() {
    // "group working room" reads most like the team room, next like the project rooms; next to
    // 212 there is a project room and no team room. With the runner-ups sharing the reading
    // (RON `kinds.runner_up_share`), the relation can prefer the project room; with the
    // decided kind alone (1) the far team room wins.
    let text = rule_text();
    let share = "runner_up_share: 0.25,";
    assert!(text.contains(share), "runner_up_share moved");
    let cache = tempfile::tempdir().unwrap();
    let phrase = "the group working room next to office 212";
    let shared = on_map("wharf.geojson", crate::common::rules(), cache.path());
    let edited = text.replace(share, "runner_up_share: 1.0,");
    let alone = on_map(
        "wharf.geojson",
        Rules::from_str(&edited, "edited.ron").unwrap(),
        cache.path(),
    );
    let top = |e: &Engine| e.ground(phrase).unwrap().top[0].id.clone();
    assert_eq!(kind_of(&shared, "211"), "project room");
    assert_eq!(top(&shared), "211");
    assert_eq!(kind_of(&alone, &top(&alone)), "team room");
}

#[test]
fn a_clause_naming_a_kind_of_the_map_is_not_read_as_the_place() {
    // "with the phone booths built into it" says what the open-plan office holds: read with
    // the head "one", the model would take the place for a phone booth.
    let cache = tempfile::tempdir().unwrap();
    let e = on_map("hq.geojson", crate::common::rules(), cache.path());
    let g = e
        .ground("the open plan area, the one with the phone booths built into it")
        .unwrap();
    let goal = g.goal.as_ref().expect("an answer");
    assert_eq!(kind_of(&e, &goal.id), "open-plan office", "{:?}", g.trace);
    assert!(
        g.readings.iter().all(|r| !r.text.contains("phone")),
        "{:?}",
        g.readings
    );
}
