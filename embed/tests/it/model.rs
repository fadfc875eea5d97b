//! The real model: shape of its vectors and the similarities beliefnav relies on.

use crate::common;

use beliefnav_embed::{cosine, EmbedError, MiniLm, ModelDir, DIM};

const PINNED_MODEL_SHA256: &str =
    "8199be6f699a395f99f89df973f9dc5285fbcfcdb2ae1a4e1201dab014f3d2a6";

fn cos(model: &mut MiniLm, a: &str, b: &str) -> f32 {
    let v = model.embed(&[a, b]).expect("embedding");
    cosine(&v[0], &v[1])
}

#[test]
fn vectors_are_384_long_and_unit_norm() {
    let mut model = common::load();
    let texts = [
        "restroom",
        "working area",
        "270",
        "",
        "the big conference room on floor 2",
    ];
    let vectors = model.embed(&texts).expect("embedding");
    assert_eq!(vectors.len(), texts.len());
    for (text, v) in texts.iter().zip(&vectors) {
        assert_eq!(v.len(), DIM, "{text:?}");
        let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
        assert!((norm - 1.0).abs() < 1e-4, "{text:?} has norm {norm}");
        assert!(v.iter().all(|x| x.is_finite()));
    }
    assert_eq!(model.dim(), DIM);
    assert!(model.embed(&[]).expect("empty input").is_empty());
}

#[test]
fn synonyms_are_closer_than_neighbours() {
    let mut model = common::load();
    let restroom_bathroom = cos(&mut model, "restroom", "bathroom");
    let restroom_kitchen = cos(&mut model, "restroom", "kitchen");
    assert!(
        restroom_bathroom > restroom_kitchen,
        "{restroom_bathroom} <= {restroom_kitchen}"
    );
    let meeting_conference = cos(&mut model, "meeting", "conference");
    let meeting_printer = cos(&mut model, "meeting", "printer");
    assert!(
        meeting_conference > meeting_printer,
        "{meeting_conference} <= {meeting_printer}"
    );
}

#[test]
fn a_vector_does_not_depend_on_its_batch() {
    let mut model = common::load();
    let alone = model.embed(&["restroom"]).expect("embedding").remove(0);
    let long = "the north wing conference room next to the main staircase and the lifts";
    let batched = model
        .embed(&["kitchen", "restroom", long])
        .expect("embedding")
        .remove(1);
    let diff = alone
        .iter()
        .zip(&batched)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(diff < 1e-5, "batching changed the vector by {diff}");
}

#[test]
fn loading_twice_works_and_gives_the_same_vectors() {
    let mut first = common::load();
    let mut second = common::load();
    let a = first.embed(&["lobby"]).expect("embedding");
    let b = second.embed(&["lobby"]).expect("embedding");
    assert_eq!(a, b);
}

#[test]
fn model_hash_is_the_pinned_one_and_files_match_manifest() {
    let dir = common::model_dir();
    assert_eq!(dir.model_hash(), PINNED_MODEL_SHA256);
    assert_eq!(common::load().model_hash(), PINNED_MODEL_SHA256);
    dir.verify().expect("files match MANIFEST");
}

#[test]
fn a_damaged_model_file_is_an_error_not_a_panic() {
    let real = common::model_dir();
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in ModelDir::FILES.iter().chain([&"MANIFEST"]) {
        if *name != "model.onnx" {
            std::os::unix::fs::symlink(real.file(name), tmp.path().join(name)).expect("symlink");
        }
    }
    std::fs::write(tmp.path().join("model.onnx"), b"not an onnx graph").expect("write");
    let dir = ModelDir::open(tmp.path()).expect("all files present");
    match MiniLm::load(&dir) {
        Err(EmbedError::Model {
            action: "loading", ..
        }) => {}
        other => panic!("expected a loading error, got {other:?}"),
    }
    assert!(matches!(dir.verify(), Err(EmbedError::HashMismatch { .. })));
}

#[test]
fn vectors_are_the_ones_fastembed_gave() {
    // Vectors recorded from the fastembed-based crate (see the file's "about"). They were
    // embedded in batches with other words, and padding moves the last bits, so the check is a
    // tolerance; on the machine that recorded them the new code gave them bit for bit.
    let text = include_str!("data/fastembed_vectors.json");
    let json: serde_json::Value = serde_json::from_str(text).expect("fixture is JSON");
    let recorded = json["vectors"].as_object().expect("vectors");
    let texts: Vec<&str> = recorded.keys().map(String::as_str).collect();
    assert!(texts.len() >= 10);
    let mut model = common::load();
    let batched = model.embed(&texts).expect("embedding");
    for (i, text) in texts.iter().enumerate() {
        let old: Vec<f32> = recorded[*text]
            .as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_f64().expect("number") as f32)
            .collect();
        assert_eq!(old.len(), DIM, "{text:?}");
        let alone = model.embed(&[text]).expect("embedding").remove(0);
        for (how, new) in [("in a batch", &batched[i]), ("alone", &alone)] {
            let diff = old
                .iter()
                .zip(new)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f32, f32::max);
            assert!(diff <= 1e-5, "{text:?} {how}: components differ by {diff}");
            let c = cosine(&old, new);
            assert!(c >= 0.99999, "{text:?} {how}: cosine {c}");
        }
    }
}

#[test]
fn damaged_tokenizer_files_are_errors_not_panics() {
    let cases: [(&str, &[u8], &str); 4] = [
        (
            "tokenizer.json",
            b"{\"not\": \"a tokenizer\"}",
            "tokenizer.json",
        ),
        ("tokenizer.json", b"\xff\xfe binary", "tokenizer.json"),
        (
            "tokenizer_config.json",
            b"{\"pad_token\": \"[PAD]\"}",
            "model_max_length",
        ),
        ("config.json", b"[1, 2", "config.json"),
    ];
    for (file, bytes, named) in cases {
        let tmp = tempfile::tempdir().expect("tempdir");
        let dir = common::model_dir_copy(tmp.path(), &[], &[(file, bytes)]);
        match MiniLm::load(&dir) {
            Err(
                err @ EmbedError::Model {
                    action: "loading", ..
                },
            ) => {
                let message = err.to_string();
                assert!(message.contains(named), "{file}: {message}");
                let help = miette::Diagnostic::help(&err)
                    .map(|h| h.to_string())
                    .unwrap_or_default();
                assert!(help.contains("fetch-model.sh"), "{file}: {help}");
            }
            other => panic!("{file}: expected a loading error, got {other:?}"),
        }
    }
}
