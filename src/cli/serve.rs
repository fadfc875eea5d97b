//! `beliefnav serve`: the HTTP server (`crate::serve`) with engines built the CLI's way.

use clap::Args;
use miette::Result;

#[allow(clippy::wildcard_imports)]
use super::*;

/// Serve grounding over HTTP: POST /v1/ground, /v1/plan; GET /v1/map, /v1/health, /metrics, /.
#[derive(Args)]
pub(super) struct ServeCmd {
    #[command(flatten)]
    args: crate::serve::ServeArgs,
    #[command(flatten)]
    matcher: MatcherArgs,
}

/// Runs `beliefnav serve`; `Ok` holds the exit code.
pub(super) fn run(args: ServeCmd, max_bytes: Option<u64>) -> Result<i32> {
    let ServeCmd { args, matcher } = args;
    let MatcherArgs {
        embedder,
        model_dir,
    } = matcher;
    // Called again on every reload, with the same matcher flags; rules whose text did
    // not change are not compiled again (a reload of the map alone).
    let cache = RulesCache::default();
    crate::serve::run(
        args,
        Box::new(move |s: &crate::serve::Source| {
            let m = MatcherArgs {
                embedder,
                model_dir: model_dir.clone(),
            };
            let args = MapArgs {
                level: s.level.as_deref(),
                lang: s.lang.as_deref(),
                osm_tags: None,
            };
            let rules = cache.get(&s.rules, max_bytes)?;
            engine_with(rules, &s.map, args, m, max_bytes)
        }),
        max_bytes.unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES),
    )?;
    Ok(0)
}
