//! Shared by the tests that need the real model: where it is, and loading it.

#![allow(dead_code)]

use std::path::Path;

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

/// A model folder in `into` whose files are symbolic links to the real model's, except those
/// named in `copy` (real copies) and `replace` (given contents). Its `optimized/` folder, where
/// loads save the optimized graph, is its own.
pub fn model_dir_copy(into: &Path, copy: &[&str], replace: &[(&str, &[u8])]) -> ModelDir {
    let real = model_dir();
    for name in ModelDir::FILES.iter().chain([&"MANIFEST"]) {
        let target = into.join(name);
        if let Some((_, bytes)) = replace.iter().find(|(n, _)| n == name) {
            std::fs::write(&target, bytes).expect("write");
        } else if copy.contains(name) {
            std::fs::copy(real.file(name), &target).expect("copy");
        } else {
            std::os::unix::fs::symlink(real.file(name), &target).expect("symlink");
        }
    }
    ModelDir::open(into).expect("all files present")
}
