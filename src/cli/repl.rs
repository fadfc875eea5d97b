//! `beliefnav repl`: ground phrases typed one per line, asking back when unsure.

use std::path::PathBuf;

use clap::Args;
use miette::Result;

use crate::{areas, interactive, QuietPipe};

#[allow(clippy::wildcard_imports)]
use super::*;

/// Ground phrases typed one per line, asking back when unsure (a blank line ends).
#[derive(Args)]
pub(super) struct ReplArgs {
    /// Rule file (RON) [default: the built-in rules]
    #[arg(long)]
    rules: Option<PathBuf>,
    /// Map file: .ron, .geojson/.json, .osm, or an IMDF folder
    #[arg(long)]
    map: PathBuf,
    #[arg(long, allow_hyphen_values = true)]
    level: Option<String>,
    #[arg(long)]
    lang: Option<String>,
    /// Area the robot stands in, by id or by label or name
    #[arg(long)]
    from: Option<String>,
    #[command(flatten)]
    matcher: MatcherArgs,
}

/// Runs `beliefnav repl`; `Ok` holds the exit code.
pub(super) fn run(args: ReplArgs, max_bytes: Option<u64>) -> Result<i32> {
    let ReplArgs {
        rules,
        map,
        level,
        lang,
        from,
        matcher,
    } = args;
    let rules = rules_or_builtin(rules.as_deref(), max_bytes)?;
    let args = MapArgs::new(&level, &lang, &None);
    let engine = engine_with(rules, &map, args, matcher, max_bytes)?;
    let from = match &from {
        Some(f) => Some(areas::resolve_id(&engine.map, f, "--from")?),
        None => None,
    };
    let stdin = std::io::stdin();
    let mut input = stdin.lock();
    let mut out = QuietPipe(std::io::stdout());
    interactive::repl(&engine, from.as_deref(), &mut input, &mut out)?;
    Ok(0)
}
