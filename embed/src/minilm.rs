//! Loading all-MiniLM-L6-v2 through fastembed and embedding texts with it.
//!
//! ONNX Runtime is a shared library that `ort` opens with `dlopen` once per process: from
//! `ORT_DYLIB_PATH` when that is set, otherwise from the model folder's `libonnxruntime.so`.
//! Each [`MiniLm::load`] then builds its own session (about a quarter of a second), so loading
//! twice works; keep one `MiniLm` per process and reuse it when you can.

use std::path::PathBuf;
use std::sync::{Mutex, PoisonError};

use fastembed::{
    InitOptionsUserDefined, Pooling, TextEmbedding, TokenizerFiles, UserDefinedEmbeddingModel,
};

use crate::model_dir::{fetch_command, MODEL_FILE, ORT_LIB_FILE};
use crate::{EmbedError, ModelDir};

/// Length of every vector: all-MiniLM-L6-v2's hidden size.
pub const DIM: usize = 384;

/// all-MiniLM-L6-v2 trained and is evaluated with inputs cut at 256 word pieces (its
/// sentence-transformers `max_seq_length`); longer inputs are truncated.
const MAX_TOKENS: usize = 256;

/// Texts per model run in [`MiniLm::embed`].
pub const BATCH: usize = 64;

/// The ONNX Runtime library this process loaded, once it is loaded.
/// The library loaded and the process's one ONNX Runtime environment, made on first use.
static ORT_LIBRARY: Mutex<Option<(PathBuf, ort::environment::Environment)>> = Mutex::new(None);

/// The loaded embedding model.
pub struct MiniLm {
    model: TextEmbedding,
    model_hash: String,
}

impl std::fmt::Debug for MiniLm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MiniLm")
            .field("model_hash", &self.model_hash)
            .finish_non_exhaustive()
    }
}

impl MiniLm {
    /// Loads ONNX Runtime (first call in the process only) and the model from `dir`, with mean
    /// pooling over tokens as sentence-transformers does for this model.
    pub fn load(dir: &ModelDir) -> Result<MiniLm, EmbedError> {
        let environment = init_onnx_runtime(dir)?;
        let read = |name: &str| {
            let path = dir.file(name);
            std::fs::read(&path).map_err(|e| EmbedError::io(path, e))
        };
        let tokenizer = TokenizerFiles {
            tokenizer_file: read("tokenizer.json")?,
            config_file: read("config.json")?,
            special_tokens_map_file: read("special_tokens_map.json")?,
            tokenizer_config_file: read("tokenizer_config.json")?,
        };
        let model = UserDefinedEmbeddingModel::new(read(MODEL_FILE)?, tokenizer)
            .with_pooling(Pooling::Mean);
        // One intra-op thread: a phrase embeds a handful of words, and on a small robot computer
        // spreading them over cores costs more in start-up and spinning than it saves (session
        // creation took 125 ms with one thread and 185 ms with two on a 2-core machine).
        let options = InitOptionsUserDefined::new()
            .with_max_length(MAX_TOKENS)
            .with_environment(environment)
            .with_intra_threads(1);
        let model = TextEmbedding::try_new_from_user_defined(model, options).map_err(|e| {
            EmbedError::Model {
                action: "loading",
                message: e.to_string(),
            }
        })?;
        Ok(MiniLm {
            model,
            model_hash: dir.model_hash().to_string(),
        })
    }

    /// Embeds `texts` into L2-normalised [`DIM`]-long vectors, in the same order.
    ///
    /// Texts are run in batches of [`BATCH`]; with this model a string's vector does not
    /// depend on what it is batched with (bit-identical, checked by the tests), so the caches
    /// may mix vectors from different calls. About 1 ms per word in batches, 2.5 ms alone.
    pub fn embed(&mut self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let mut out = Vec::with_capacity(texts.len());
        for chunk in texts.chunks(BATCH) {
            let vectors = self
                .model
                .embed(chunk, None)
                .map_err(|e| EmbedError::Model {
                    action: "embedding",
                    message: e.to_string(),
                })?;
            if vectors.len() != chunk.len() {
                return Err(EmbedError::Model {
                    action: "embedding",
                    message: format!(
                        "the model returned {} vectors for {} texts",
                        vectors.len(),
                        chunk.len()
                    ),
                });
            }
            for v in vectors {
                out.push(normalised(v)?);
            }
        }
        Ok(out)
    }

    /// sha256 (hex) of `model.onnx`, from the folder's `MANIFEST`.
    pub fn model_hash(&self) -> &str {
        &self.model_hash
    }

    /// Length of the vectors, [`DIM`].
    pub fn dim(&self) -> usize {
        DIM
    }
}

fn normalised(mut v: Vec<f32>) -> Result<Vec<f32>, EmbedError> {
    let bad = |message: String| EmbedError::Model {
        action: "embedding",
        message,
    };
    if v.len() != DIM {
        return Err(bad(format!(
            "the model returned a {}-long vector, expected {DIM}",
            v.len()
        )));
    }
    let norm = v
        .iter()
        .map(|x| f64::from(*x) * f64::from(*x))
        .sum::<f64>()
        .sqrt();
    if norm == 0.0 || !norm.is_finite() {
        return Err(bad(format!("the model returned a vector of norm {norm}")));
    }
    for x in &mut v {
        *x = (f64::from(*x) / norm) as f32;
    }
    Ok(v)
}

/// Opens ONNX Runtime once per process. A failed attempt is not remembered, so a later call
/// (e.g. after fixing the folder) tries again.
fn init_onnx_runtime(dir: &ModelDir) -> Result<ort::environment::Environment, EmbedError> {
    let mut loaded = ORT_LIBRARY.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((_, environment)) = loaded.as_ref() {
        return Ok(environment.clone());
    }
    let from_env = std::env::var_os("ORT_DYLIB_PATH").filter(|v| !v.is_empty());
    let path = match &from_env {
        Some(p) => PathBuf::from(p),
        None => dir.file(ORT_LIB_FILE),
    };
    // Telemetry off: ONNX Runtime would otherwise keep a usage database under
    // ~/.cache/Microsoft at every start (30 ms here), and nothing of beliefnav reports home.
    let builder = ort::init_from(&path).map_err(|e| EmbedError::OnnxRuntime {
        help: if from_env.is_some() {
            "ORT_DYLIB_PATH is set and takes precedence over the model folder; unset it to use the \
             library that scripts/fetch-model.sh installs"
                .to_string()
        } else {
            format!(
                "the library comes from the onnxruntime 1.31.1 wheel; run `{}`",
                fetch_command(dir.path())
            )
        },
        path: path.clone(),
        message: e.to_string(),
    })?;
    let environment =
        builder
            .with_telemetry(false)
            .build()
            .map_err(|e| EmbedError::OnnxRuntime {
                help:
                    "this ONNX Runtime library could not start; run `scripts/fetch-model.sh` again"
                        .to_string(),
                path: path.clone(),
                message: e.to_string(),
            })?;
    *loaded = Some((path, environment.clone()));
    Ok(environment)
}
