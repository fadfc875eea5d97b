//! Re-embeds the strings of disk-cache files and compares the vectors with the stored ones.
//!
//!     cargo run --release -p beliefnav-embed --example emb_check -- ~/.cache/beliefnav/embeddings/*.emb
//!
//! A cache file written by another build (e.g. before a change of the embedding code) holds
//! that build's vectors; this prints, per file, how many vectors are bit-identical now, the
//! largest absolute difference of a component and the smallest cosine. Strings are embedded in
//! sorted order in batches of `BATCH`, as `CachedEmbedder::embed_set` does for a map.

use beliefnav_embed::{cosine, MiniLm, ModelDir, BATCH};

/// The strings and vectors of a cache file (layout in `disk_cache.rs`), unchecked.
fn decode(bytes: &[u8]) -> Option<Vec<(String, Vec<f32>)>> {
    let u32_at = |at: usize| -> Option<u32> {
        Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?))
    };
    let mut at = 8 + 64;
    let dim = u32_at(at)? as usize;
    let count = u32_at(at + 4)? as usize;
    at += 8;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let len = u32_at(at)? as usize;
        at += 4;
        let text = String::from_utf8(bytes.get(at..at + len)?.to_vec()).ok()?;
        at += len;
        let vector = bytes
            .get(at..at + 4 * dim)?
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        at += 4 * dim;
        out.push((text, vector));
    }
    Some(out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = ModelDir::locate()?;
    let mut model = MiniLm::load(&dir)?;
    let mut all = (0usize, 0usize, 0f32, 1f32);
    for path in std::env::args().skip(1) {
        let bytes = std::fs::read(&path)?;
        let Some(entries) = decode(&bytes) else {
            println!("{path}: not a cache file");
            continue;
        };
        let texts: Vec<&str> = entries.iter().map(|(t, _)| t.as_str()).collect();
        let mut now = Vec::with_capacity(texts.len());
        for chunk in texts.chunks(BATCH) {
            now.extend(model.embed(chunk)?);
        }
        let (mut same, mut max_diff, mut min_cos) = (0, 0f32, 1f32);
        for ((_, old), new) in entries.iter().zip(&now) {
            same += usize::from(old == new);
            let diff = old
                .iter()
                .zip(new)
                .map(|(a, b)| (a - b).abs())
                .fold(0f32, f32::max);
            max_diff = max_diff.max(diff);
            min_cos = min_cos.min(cosine(old, new));
        }
        println!(
            "{path}: {} strings, {same} bit-identical, max |diff| {max_diff:e}, min cosine {min_cos}",
            entries.len()
        );
        all = (
            all.0 + entries.len(),
            all.1 + same,
            all.2.max(max_diff),
            all.3.min(min_cos),
        );
    }
    println!(
        "all: {} strings, {} bit-identical, max |diff| {:e}, min cosine {}",
        all.0, all.1, all.2, all.3
    );
    Ok(())
}
