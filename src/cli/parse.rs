//! `beliefnav parse`: a phrase's modifier chain, without a map (stage 5 alone).

use std::path::PathBuf;

use clap::Args;
use miette::{IntoDiagnostic, Result};

use crate::{emit_raw, render};

#[allow(clippy::wildcard_imports)]
use super::*;

/// Parse a phrase into its modifier chain, without a map.
#[derive(Args)]
pub(super) struct ParseArgs {
    rules: PathBuf,
    phrase: String,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

/// Runs `beliefnav parse`; `Ok` holds the exit code.
pub(super) fn run(args: ParseArgs, max_bytes: Option<u64>) -> Result<i32> {
    let ParseArgs {
        rules,
        phrase,
        format,
    } = args;
    let rules = load_rules(&rules, max_bytes)?;
    let cmd = rules.grammar.parse(&phrase)?;
    match format {
        Format::Json => outln!("{}", serde_json::to_string_pretty(&cmd).into_diagnostic()?),
        Format::Text => emit_raw(&render::printable_lines(&render::command(&cmd))),
    }
    Ok(0)
}
