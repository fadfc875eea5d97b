//! `beliefnav bench`: accuracy and latency over a query file (`crate::bench`), and the paper's
//! single-update benchmark (`bench synth`).

use std::path::PathBuf;

use beliefnav_engine::map::Map;
use beliefnav_engine::Engine;
use clap::{Args, Subcommand};
use miette::Result;

use super::{engine, map_params, matcher_failure, rules_or_builtin, Format, MapArgs, MatcherArgs};

/// The arguments of `bench` (a query file) or its `synth` subcommand.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub(super) struct BenchArgs {
    #[command(subcommand)]
    synth: Option<BenchCmd>,
    #[arg(long, required = true)]
    rules: Option<PathBuf>,
    #[arg(long, required = true)]
    map: Option<PathBuf>,
    /// One level of an IMDF venue, "BUILDING NAME:LEVEL SHORT NAME"
    #[arg(long, allow_hyphen_values = true)]
    level: Option<String>,
    /// Preferred language of IMDF labels and OSM names, e.g. "en" (default), "de" or "ru"
    #[arg(long)]
    lang: Option<String>,
    /// OSM tag table (RON) to use instead of the built-in rules/osm.ron
    #[arg(long, value_name = "FILE")]
    osm_tags: Option<PathBuf>,
    /// JSONL: {"qid": ..., "text": ..., "target": optional id, "from": optional id}
    #[arg(required = true)]
    queries: Option<PathBuf>,
    /// Also report per-query latency (p50/p99) and queries/s, cold (first run) and warm
    #[arg(long)]
    timing: bool,
    /// With --format json, also list each query's phrase-level kind matches, with every kind's
    /// cosine, and the target's kind (what bench/calibrate.py fits the calibration on)
    #[arg(long)]
    phrase_readings: bool,
    /// Longest line of the query file, in bytes
    #[arg(long, default_value_t = 65_536, value_name = "BYTES")]
    max_line_bytes: usize,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    #[command(flatten)]
    matcher: MatcherArgs,
}

#[derive(Subcommand)]
pub(super) enum BenchCmd {
    /// The paper's single-update benchmark (Sec. IV-A): update type, direction and precise-area accuracy.
    Synth {
        #[arg(long)]
        map: PathBuf,
        /// Rule file (default: the shipped rules/default.ron)
        #[arg(long)]
        rules: Option<PathBuf>,
        /// Modifiers generated per key area and update type (the paper's K; at most 100)
        #[arg(long, default_value_t = 10,
              value_parser = clap::value_parser!(u64).range(1..=beliefnav_engine::synth::MAX_K as u64))]
        k: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
}

/// Runs `beliefnav bench`; `Ok` holds the exit code.
pub(super) fn run(args: BenchArgs, max_bytes: Option<u64>) -> Result<i32> {
    if let Some(BenchCmd::Synth {
        map,
        rules,
        k,
        seed,
        format,
    }) = args.synth
    {
        let rules = rules_or_builtin(rules.as_deref(), max_bytes)?;
        let map = Map::load(&map, &map_params(&rules, max_bytes))?;
        // clap bounds k by synth::MAX_K.
        crate::bench::synth(&Engine::new(map, rules), k as usize, seed, format)?;
        return Ok(0);
    }
    let BenchArgs {
        rules,
        map,
        level,
        lang,
        osm_tags,
        queries,
        format,
        matcher,
        timing,
        phrase_readings,
        max_line_bytes,
        ..
    } = args;
    // clap enforces these three when no subcommand is given.
    let (Some(rules), Some(map), Some(queries)) = (rules, map, queries) else {
        return Err(miette::miette!(
            help = "beliefnav bench --rules RULES --map MAP QUERIES.jsonl",
            "bench needs --rules, --map and a query file"
        ));
    };
    let engine = engine(
        &rules,
        &map,
        MapArgs::new(&level, &lang, &osm_tags),
        matcher,
        max_bytes,
    )?;
    let limits = crate::bench::Limits {
        max_file_bytes: max_bytes.unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES),
        max_line_bytes,
    };
    crate::bench::run(&engine, &queries, format, timing, phrase_readings, &limits)?;
    matcher_failure(&engine)?;
    Ok(0)
}
