//! The model's graph as an ONNX Runtime session: optimized once, then kept on disk.
//!
//! The model stores its weights as int8 that the graph casts and scales to f32 at every run.
//! ONNX Runtime's optimizer folds those into f32 constants and fuses a few operators, which
//! makes a run about 6x faster (single words: 4 ms against 27 ms unoptimized) but was most of
//! a start: building the session at Level 3 as fastembed did cost 490 M instructions of a
//! 710 M-instruction load. So the first load optimizes (Level 2, "extended") and saves the
//! result in ONNX Runtime's own format as `<model folder>/optimized/<key>.ort` (about 90 MB:
//! the weights are f32 there); later loads map that file and build the session with
//! optimization off, the weights used in place (210 M instructions).
//!
//! The vectors are the same to the last bit either way, and the same as fastembed's Level 3
//! session gave (670 strings compared). Level 3 adds only memory-layout changes for
//! convolutions, of which this graph has none, and its saved form would be tied to the CPU that
//! made it; Level 2's is not.
//!
//! The key is a hash of everything the saved graph derives from: the model's hash, size and
//! modification time, and the path, size and modification time of the ONNX Runtime library.
//! Replacing either file gives a new key; the old file is removed when the new one is saved.
//! A saved graph that does not load is made again and replaces it; a folder that cannot be
//! written only means that every load optimizes.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use ort::environment::Environment;
use ort::session::builder::GraphOptimizationLevel;
use ort::session::Session;
use sha2::{Digest, Sha256};

use crate::mapped::Mapped;
use crate::model_dir::{hex, MODEL_FILE};
use crate::onnx::{builder, config, loading};
use crate::{EmbedError, ModelDir};

/// The folder, inside the model folder, that holds saved graphs.
pub(crate) const OPTIMIZED_DIR: &str = "optimized";

/// Largest saved graph that is loaded (the real one is about 90 MB).
const MAX_SAVED_BYTES: u64 = 1 << 30;

/// Temporary files older than this are left-overs of a load that died while saving.
const STALE_TEMP_SECS: u64 = 3600;

/// Where a [`crate::MiniLm`]'s session came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GraphSource {
    /// The optimized graph saved by an earlier load was used.
    Saved,
    /// The model was optimized by this load; `saved` tells whether the result was written for
    /// the next loads.
    Optimized {
        /// Whether the optimized graph was written to the model folder.
        saved: bool,
    },
}

/// A session and, when it was built from a saved graph, the mapped file it reads its weights
/// from.
pub(crate) struct Graph {
    // Declared before `_bytes`, so it is dropped first: ONNX Runtime was told to use the
    // saved graph's bytes in place (`session.use_ort_model_bytes_for_initializers`), so the
    // session must never outlive them. Neither field is ever moved out of a `Graph`.
    session: Session,
    _bytes: Option<Mapped>,
}

impl Graph {
    pub fn session(&self) -> &Session {
        &self.session
    }

    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }
}

/// A session for the model in `dir` on the ONNX Runtime loaded from `runtime`: from the saved
/// graph when there is a good one, else optimized now (and saved when the folder allows).
pub(crate) fn load(
    dir: &ModelDir,
    environment: &Environment,
    runtime: &Path,
) -> Result<(Graph, GraphSource), EmbedError> {
    let saved_path =
        key(dir, runtime).map(|key| dir.file(OPTIMIZED_DIR).join(format!("{key}.ort")));
    if let Some(path) = &saved_path {
        if let Some(bytes) = Mapped::open(path, MAX_SAVED_BYTES) {
            // A file that does not load (damaged, or made by another build of ONNX Runtime
            // that left the key unchanged) is made again below.
            if let Ok(session) = from_saved(environment, bytes.bytes()) {
                let graph = Graph {
                    session,
                    _bytes: Some(bytes),
                };
                return Ok((graph, GraphSource::Saved));
            }
        }
    }
    let model_path = dir.file(MODEL_FILE);
    let model = std::fs::read(&model_path).map_err(|e| EmbedError::io(model_path, e))?;
    let (session, saved) = optimize(environment, &model, saved_path.as_deref())?;
    let graph = Graph {
        session,
        _bytes: None,
    };
    Ok((graph, GraphSource::Optimized { saved }))
}

/// A session on a saved graph, optimization off and the weights used where they are.
fn from_saved(environment: &Environment, bytes: &[u8]) -> Result<Session, EmbedError> {
    let mut b = builder(environment, GraphOptimizationLevel::Disable)?;
    b = config(b, "session.load_model_format", "ORT")?;
    b = config(b, "session.use_ort_model_bytes_directly", "1")?;
    b = config(b, "session.use_ort_model_bytes_for_initializers", "1")?;
    b.commit_from_memory(bytes).map_err(loading)
}

/// A session on `model` optimized at Level 2, and whether the optimized graph was saved at
/// `save_to`. Saving goes through a temporary file renamed into place, so a reader never maps
/// half a file; when saving fails in any way the session is built without it.
fn optimize(
    environment: &Environment,
    model: &[u8],
    save_to: Option<&Path>,
) -> Result<(Session, bool), EmbedError> {
    if let Some((path, temp)) = save_to.and_then(|p| Some((p, temp_file(p)?))) {
        let session = builder(environment, GraphOptimizationLevel::Level2)
            .and_then(|b| config(b, "session.save_model_format", "ORT"))
            .and_then(|b| {
                b.with_optimized_model_path(&temp)
                    .map_err(|e| loading(e.to_string()))
            })
            .and_then(|mut b| b.commit_from_memory(model).map_err(loading));
        if let Ok(session) = session {
            let saved = persist(&temp, path);
            if saved {
                remove_stale(path);
            } else {
                let _ = std::fs::remove_file(&temp);
            }
            return Ok((session, saved));
        }
        // Most likely the model itself is bad; building again without saving gives its error
        // (or a session, if only the saving failed).
        let _ = std::fs::remove_file(&temp);
    }
    let mut b = builder(environment, GraphOptimizationLevel::Level2)?;
    let session = b.commit_from_memory(model).map_err(loading)?;
    Ok((session, false))
}

/// The key of the saved graph for the model in `dir` and the library at `runtime`, or `None`
/// when either file cannot be examined (then nothing is saved or loaded).
fn key(dir: &ModelDir, runtime: &Path) -> Option<String> {
    let stamp = |path: &Path| -> Option<(u64, u128)> {
        let meta = std::fs::metadata(path).ok()?;
        let modified = meta.modified().ok()?.duration_since(UNIX_EPOCH).ok()?;
        Some((meta.len(), modified.as_nanos()))
    };
    let (model_len, model_time) = stamp(&dir.file(MODEL_FILE))?;
    let (lib_len, lib_time) = stamp(runtime)?;
    let mut h = Sha256::new();
    h.update(b"beliefnav optimized graph v1: level 2, ort format\x00");
    let mut field = |bytes: &[u8]| {
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    };
    field(dir.model_hash().as_bytes());
    field(&model_len.to_le_bytes());
    field(&model_time.to_le_bytes());
    field(runtime.as_os_str().as_encoded_bytes());
    field(&lib_len.to_le_bytes());
    field(&lib_time.to_le_bytes());
    Some(hex(&h.finalize()))
}

/// Creates the folder of `path` and an empty temporary file beside it for ONNX Runtime to
/// write into; `None` when the folder is not writable.
fn temp_file(path: &Path) -> Option<PathBuf> {
    let folder = path.parent()?;
    std::fs::create_dir_all(folder).ok()?;
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let name = path.file_name()?.to_string_lossy();
    let temp = folder.join(format!(".{name}.{}.{nanos}.tmp", std::process::id()));
    std::fs::File::create(&temp).ok()?;
    Some(temp)
}

/// Flushes the written graph and renames it to its key; whether that worked.
fn persist(temp: &Path, path: &Path) -> bool {
    let written = std::fs::File::open(temp)
        .and_then(|f| {
            let len = f.metadata()?.len();
            f.sync_all()?;
            Ok(len)
        })
        .is_ok_and(|len| len > 0);
    written && std::fs::rename(temp, path).is_ok()
}

/// Removes, beside the graph just saved at `path`, the graphs of other keys and temporary
/// files left by loads that died while saving. Failures are ignored: these are only space.
fn remove_stale(path: &Path) {
    let (Some(folder), Some(keep)) = (path.parent(), path.file_name()) else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        if name == keep {
            continue;
        }
        let name = name.to_string_lossy();
        let old_temp = name.starts_with('.')
            && name.ends_with(".tmp")
            && entry
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > STALE_TEMP_SECS);
        if old_temp || (name.ends_with(".ort") && !name.starts_with('.')) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}
