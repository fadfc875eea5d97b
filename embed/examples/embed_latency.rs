//! Time to load the model and to embed single words, in this process.
//!
//!     cargo run --release -p beliefnav-embed --example embed_latency [-- RUNS [BATCHES]]
//!
//! Prints the load time (ONNX Runtime, session and tokenizer), then the median and minimum of
//! RUNS (default 40) single-word embeddings and the median of BATCHES (default 5) batches of
//! [`BATCH`] words. BENCHMARKS.md's start-up section quotes it.

use std::time::Instant;

use beliefnav_embed::{MiniLm, ModelDir, BATCH};

const WORDS: &str = "kitchen lunch heat microwave pantry restroom toilet lavatory bathroom \
    meeting conference boardroom office desk workspace printer copier lobby reception \
    entrance exit stairs staircase elevator lift corridor hallway cafeteria canteen coffee \
    lounge library archive storage closet server laboratory workshop garage parking garden \
    terrace balcony roof basement cellar attic studio gym shower locker wardrobe nursery";

fn ms(d: std::time::Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = |n: usize, default: usize| -> Result<usize, std::num::ParseIntError> {
        std::env::args().nth(n).map_or(Ok(default), |s| s.parse())
    };
    let (runs, batches) = (arg(1, 40)?.max(1), arg(2, 5)?);
    let words: Vec<&str> = WORDS.split_whitespace().collect();
    let t = Instant::now();
    let dir = ModelDir::locate()?;
    let mut model = MiniLm::load(&dir)?;
    let load = t.elapsed();
    let mut single = Vec::with_capacity(runs);
    for i in 0..runs {
        let word = words[i % words.len()];
        let t = Instant::now();
        model.embed(&[word])?;
        single.push(ms(t.elapsed()));
    }
    let batch: Vec<&str> = words.iter().cycle().take(BATCH).copied().collect();
    let mut batched = Vec::new();
    for _ in 0..batches {
        let t = Instant::now();
        model.embed(&batch)?;
        batched.push(ms(t.elapsed()));
    }
    let stats = model.load_stats();
    print!(
        "load {:.1} ms (graph {:?}: runtime {:.1} ms, session {:.1} ms, tokenizer {:.1} ms on a \
         second thread); single word: first {:.2} ms, median {:.2} ms, min {:.2} ms ({runs} runs)",
        ms(load),
        stats.graph,
        ms(stats.runtime),
        ms(stats.session),
        ms(stats.tokenizer),
        single[0],
        median(single.clone()),
        single.iter().copied().fold(f64::INFINITY, f64::min),
    );
    if batched.is_empty() {
        println!();
    } else {
        println!("; batch of {BATCH}: median {:.1} ms", median(batched));
    }
    Ok(())
}
