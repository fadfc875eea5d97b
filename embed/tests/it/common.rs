//! Shared by the tests that need the real model: where it is, and loading it.

#![allow(dead_code)]

use beliefnav_embed::{MiniLm, ModelDir};

/// The real model folder (`BELIEFNAV_MODEL_DIR` or the default place). Fails the test, with the
/// command to run, when it is not there: these tests never fall back to a mock.
pub fn model_dir() -> ModelDir {
    match ModelDir::locate() {
        Ok(dir) => dir,
        Err(e) => panic!(
            "these tests need the real all-MiniLM-L6-v2 model: {e}\n\
             run `scripts/fetch-model.sh` from the repository root first (CI does), or point \
             BELIEFNAV_MODEL_DIR at a folder it filled"
        ),
    }
}

pub fn load() -> MiniLm {
    let dir = model_dir();
    MiniLm::load(&dir)
        .unwrap_or_else(|e| panic!("loading the model from {}: {e}", dir.path().display()))
}
