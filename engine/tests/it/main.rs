//! The integration tests of `beliefnav-engine`, as one test binary: each file is a module, and
//! `common` holds the shipped rules (compiled once for the whole binary, `common::rules()`) and
//! small maps. One binary instead of one per file, because each binary linked the whole engine
//! (fastembed and ort included) and compiled the rules again.
//!
//! Snapshots live in `engine/tests/it/snapshots/` as `it__<module>__<name>.snap`; proptest's
//! recorded seeds in `engine/tests/proptest-regressions/<module>.txt` (where proptest looks for
//! a test file beside a `main.rs`); the fixtures are the root's `tests/fixtures/`.

mod common;

mod adjacency;
mod approach;
mod check;
mod comparative;
mod contents;
mod contradiction;
mod corridors;
mod explain;
mod floors;
mod frames;
mod fuzz_corpus;
mod invariants;
mod layers;
mod levels;
mod limits;
mod maps;
mod minilm;
mod osm_real;
mod outline;
mod paper;
mod parts;
mod phrase_kinds;
mod plan;
mod points;
mod pose;
mod query;
mod relations;
mod render;
mod robust;
mod selectors;
mod synth;
mod terms;
mod trust;
mod vertical;
mod walking;
mod walls;
mod whole_map;
mod wings;
