//! Loading all-MiniLM-L6-v2 into an ONNX Runtime session and embedding texts with it.
//!
//! ONNX Runtime is a shared library opened once per process. Each [`MiniLm::load`] builds its
//! own session, from the optimized graph an earlier load saved when there is one, so loading
//! twice works; keep one `MiniLm` per process and reuse it when you can.
//!
//! The vectors are the ones fastembed 7.7 produced for this model, bit for bit: the same
//! tokenizer set-up ([`crate::tokenizer`]), the same batches, mean pooling over the attention
//! mask and L2 normalisation computed in the same order, in f32.

use std::time::{Duration, Instant};

use ort::session::Session;
use ort::value::Tensor;

use crate::graph::{self, Graph, GraphSource};
use crate::tokenizer::{Batch, Tokenizer, TokenizerFiles};
use crate::{onnx, EmbedError, ModelDir};

/// Length of every vector: all-MiniLM-L6-v2's hidden size.
pub const DIM: usize = 384;

/// all-MiniLM-L6-v2 trained and is evaluated with inputs cut at 256 word pieces (its
/// sentence-transformers `max_seq_length`); longer inputs are truncated.
const MAX_TOKENS: usize = 256;

/// Texts per model run in [`MiniLm::embed`].
pub const BATCH: usize = 64;

/// The outputs fastembed looked for, in its order, when the graph has more than one.
const OUTPUT_NAMES: [&str; 3] = ["text_embeds", "last_hidden_state", "sentence_embedding"];

/// How a [`MiniLm`] was loaded and how long each part took.
#[derive(Debug, Clone)]
pub struct LoadStats {
    /// Whether the session came from the saved optimized graph.
    pub graph: GraphSource,
    /// Opening ONNX Runtime: the library and its environment (once per process; near zero
    /// for later loads).
    pub runtime: Duration,
    /// Building the session.
    pub session: Duration,
    /// Reading the tokenizer, on a second thread while the session was built.
    pub tokenizer: Duration,
    /// The whole [`MiniLm::load`].
    pub total: Duration,
}

/// The loaded embedding model.
pub struct MiniLm {
    graph: Graph,
    tokenizer: Tokenizer,
    /// Whether the graph takes `token_type_ids` (BERT exports do).
    token_type_ids: bool,
    /// The output holding the token vectors.
    output: String,
    model_hash: String,
    stats: LoadStats,
}

impl std::fmt::Debug for MiniLm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MiniLm")
            .field("model_hash", &self.model_hash)
            .field("output", &self.output)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl MiniLm {
    /// Loads ONNX Runtime (first call in the process only), the model and its tokenizer from
    /// `dir`. The session comes from the optimized graph saved in the model folder by an
    /// earlier load, or is optimized now and saved ([`crate::graph`]); the tokenizer is read on
    /// a second thread meanwhile.
    pub fn load(dir: &ModelDir) -> Result<MiniLm, EmbedError> {
        let start = Instant::now();
        let (environment, runtime) = onnx::environment(dir)?;
        let runtime_time = start.elapsed();
        let (graph, tokenizer) = std::thread::scope(|scope| {
            let tokenizer = scope.spawn(|| {
                let t = Instant::now();
                let tokenizer = TokenizerFiles::read(dir.path())
                    .and_then(|files| Tokenizer::load(&files, MAX_TOKENS));
                tokenizer.map(|tokenizer| (tokenizer, t.elapsed()))
            });
            let t = Instant::now();
            let graph = graph::load(dir, &environment, &runtime)
                .map(|(graph, source)| (graph, source, t.elapsed()));
            let tokenizer = tokenizer.join().unwrap_or_else(|_| {
                Err(EmbedError::Model {
                    action: "loading",
                    message: "reading the tokenizer failed unexpectedly".into(),
                })
            });
            (graph, tokenizer)
        });
        let (graph, source, session_time) = graph?;
        let (tokenizer, tokenizer_time) = tokenizer?;
        let session = graph.session();
        let token_type_ids = session
            .inputs()
            .iter()
            .any(|input| input.name() == "token_type_ids");
        let output = output_name(session)?;
        Ok(MiniLm {
            graph,
            tokenizer,
            token_type_ids,
            output,
            model_hash: dir.model_hash().to_string(),
            stats: LoadStats {
                graph: source,
                runtime: runtime_time,
                session: session_time,
                tokenizer: tokenizer_time,
                total: start.elapsed(),
            },
        })
    }

    /// Embeds `texts` into L2-normalised [`DIM`]-long vectors, in the same order.
    ///
    /// Texts are run in batches of [`BATCH`]; with this model a string's vector does not
    /// depend on what it is batched with (to 1e-5, checked by the tests), so the caches
    /// may mix vectors from different calls. About 2 ms per word in batches of [`BATCH`] and
    /// 3-5 ms for one word alone on a busy 2-core machine (`examples/embed_latency.rs`).
    pub fn embed(&mut self, texts: &[&str]) -> Result<Vec<Vec<f32>>, EmbedError> {
        let mut out = Vec::with_capacity(texts.len());
        for chunk in texts.chunks(BATCH) {
            let batch = self.tokenizer.encode(chunk)?;
            let vectors = self.run(&batch)?;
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

    /// One model run over a tokenized batch: the mean-pooled, fastembed-normalised vectors.
    fn run(&mut self, batch: &Batch) -> Result<Vec<Vec<f32>>, EmbedError> {
        let failed = |e: ort::Error| EmbedError::Model {
            action: "embedding",
            message: e.to_string(),
        };
        let shape = [batch.texts, batch.tokens];
        let tensor = |data: &Vec<i64>| Tensor::from_array((shape, data.clone())).map_err(failed);
        let mut inputs = ort::inputs![
            "input_ids" => tensor(&batch.input_ids)?,
            "attention_mask" => tensor(&batch.attention_mask)?,
        ];
        if self.token_type_ids {
            inputs.push((
                "token_type_ids".into(),
                tensor(&batch.token_type_ids)?.into(),
            ));
        }
        let outputs = self.graph.session_mut().run(inputs).map_err(failed)?;
        let (shape, data) = outputs[self.output.as_str()]
            .try_extract_tensor::<f32>()
            .map_err(failed)?;
        let dims: Vec<i64> = shape.iter().copied().collect();
        mean_pooled(&dims, data, batch)
    }

    /// How this model was loaded.
    pub fn load_stats(&self) -> &LoadStats {
        &self.stats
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

/// The graph output with the token vectors, chosen as fastembed chose it: the only one, or
/// else the first of [`OUTPUT_NAMES`] the graph has.
fn output_name(session: &Session) -> Result<String, EmbedError> {
    let names: Vec<&str> = session.outputs().iter().map(|o| o.name()).collect();
    let found = match names.as_slice() {
        [only] => Some(*only),
        _ => OUTPUT_NAMES.into_iter().find(|n| names.contains(n)),
    };
    found.map(str::to_string).ok_or_else(|| EmbedError::Model {
        action: "loading",
        message: format!("the graph has none of the outputs {OUTPUT_NAMES:?}, only {names:?}"),
    })
}

/// Mean of each text's token vectors over its attention mask, then fastembed's L2
/// normalisation; the sums run over the tokens in order, in f32, as ndarray's `sum_axis` did
/// in fastembed, so the vectors are the same to the last bit.
fn mean_pooled(dims: &[i64], data: &[f32], batch: &Batch) -> Result<Vec<Vec<f32>>, EmbedError> {
    let (texts, tokens) = (batch.texts, batch.tokens);
    if dims.len() != 3
        || dims[0] != texts as i64
        || dims[1] != tokens as i64
        || data.len() != texts * tokens * dims[2].max(0) as usize
    {
        return Err(EmbedError::Model {
            action: "embedding",
            message: format!(
                "the model returned a tensor of shape {dims:?} for {texts} texts of {tokens} tokens"
            ),
        });
    }
    let dim = dims[2] as usize;
    let mut out = Vec::with_capacity(texts);
    for b in 0..texts {
        let mask = &batch.attention_mask[b * tokens..(b + 1) * tokens];
        let mut sum = vec![0f32; dim];
        let mut count = vec![0f32; dim];
        for (t, &m) in mask.iter().enumerate() {
            let m = m as f32;
            let row = &data[(b * tokens + t) * dim..(b * tokens + t + 1) * dim];
            for ((s, c), x) in sum.iter_mut().zip(count.iter_mut()).zip(row) {
                *s += m * x;
                *c += m;
            }
        }
        let mean: Vec<f32> = sum
            .iter()
            .zip(&count)
            .map(|(s, &c)| s / if c == 0.0 { 1.0 } else { c })
            .collect();
        out.push(fastembed_normalize(&mean));
    }
    Ok(out)
}

/// fastembed's `normalize`, kept so that the vectors stay what they were; [`normalised`] then
/// renormalises in f64 as before.
fn fastembed_normalize(v: &[f32]) -> Vec<f32> {
    let norm = (v.iter().map(|val| val * val).sum::<f32>()).sqrt();
    let epsilon = 1e-12;
    v.iter().map(|&val| val / (norm + epsilon)).collect()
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
