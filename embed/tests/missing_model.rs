//! Without a model folder every entry point fails with an error that says what to run.
//! (Its own test binary, not a module of tests/it: one test sets `BELIEFNAV_MODEL_DIR` for the
//! whole process, and the tests there that load the real model find it through that variable.)

use beliefnav_embed::{EmbedError, ModelDir};

#[test]
fn a_missing_folder_names_the_fetch_script_and_the_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("no-model-here");
    let err = ModelDir::open(&dir).expect_err("the folder does not exist");
    let message = err.to_string();
    assert!(message.contains("scripts/fetch-model.sh"), "{message}");
    assert!(message.contains(&dir.display().to_string()), "{message}");
    let help = miette::Diagnostic::help(&err)
        .map(|h| h.to_string())
        .unwrap_or_default();
    assert!(help.contains("fetch-model.sh"), "{help}");
    assert!(matches!(err, EmbedError::ModelMissing { .. }));
}

#[test]
fn a_folder_missing_one_file_names_that_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in ModelDir::FILES.iter().chain([&"MANIFEST"]) {
        if *name != "tokenizer.json" {
            std::fs::write(tmp.path().join(name), b"x").expect("write");
        }
    }
    let message = ModelDir::open(tmp.path())
        .expect_err("tokenizer.json is missing")
        .to_string();
    assert!(message.contains("tokenizer.json"), "{message}");
    assert!(message.contains("fetch-model.sh"), "{message}");
}

#[test]
fn a_bad_manifest_is_an_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in ModelDir::FILES {
        std::fs::write(tmp.path().join(name), b"x").expect("write");
    }
    std::fs::write(tmp.path().join("MANIFEST"), "not a manifest\n").expect("write");
    let err = ModelDir::open(tmp.path()).expect_err("bad MANIFEST");
    assert!(matches!(err, EmbedError::BadManifest { .. }), "{err:?}");
}

#[test]
fn the_default_folder_follows_beliefnav_model_dir() {
    // The only test of this binary that touches the environment.
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("elsewhere");
    std::env::set_var("BELIEFNAV_MODEL_DIR", &dir);
    assert_eq!(ModelDir::default_path().expect("default path"), dir);
    let message = ModelDir::locate().expect_err("nothing there").to_string();
    assert!(
        message.contains(&format!("scripts/fetch-model.sh {}", dir.display())),
        "{message}"
    );
}
