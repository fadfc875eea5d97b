//! `beliefnav check`: every problem of a map and a rule file as a diagnostic pointing into it.

use std::path::PathBuf;

use beliefnav_engine::check;
use clap::Args;
use miette::Result;

#[allow(clippy::wildcard_imports)]
use super::*;

/// Validate a map (and optionally a rule file): errors and warnings pointing into the files.
#[derive(Args)]
pub(super) struct CheckArgs {
    /// Map file or IMDF folder
    #[arg(long)]
    map: Option<PathBuf>,
    #[arg(long, allow_hyphen_values = true)]
    level: Option<String>,
    /// Preferred language of IMDF labels and OSM names
    #[arg(long)]
    lang: Option<String>,
    /// OSM tag table (RON) to use instead of the built-in rules/osm.ron
    #[arg(long, value_name = "FILE")]
    osm_tags: Option<PathBuf>,
    /// Rule file to check (its parameters also apply to the map check)
    #[arg(long)]
    rules: Option<PathBuf>,
}

/// Runs `beliefnav check`; `Ok` holds the exit code.
pub(super) fn run(args: CheckArgs, max_bytes: Option<u64>) -> Result<i32> {
    let mut code = 0;
    let CheckArgs {
        map,
        level,
        lang,
        osm_tags,
        rules,
    } = args;
    if map.is_none() && rules.is_none() {
        return Err(miette::miette!(
            code = "beliefnav::usage",
            help = "beliefnav check --map maps/office.ron [--rules rules/default.ron]",
            "nothing to check: give --map and/or --rules"
        ));
    }
    let mut reports = Vec::new();
    let loaded = match &rules {
        Some(r) => {
            let max = max_bytes.unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES);
            reports.push(check::check_rules_file_with(r, max));
            Rules::load_limited(r, max).ok()
        }
        None => None,
    };
    if let Some(m) = &map {
        let mut params = loaded
            .as_ref()
            .map(|r| r.file.map.clone())
            .unwrap_or_default();
        if let Some(m) = max_bytes {
            params.max_file_bytes = m;
        }
        let known = check::known_categories(loaded.as_ref().map(|r| &r.file));
        let opts = beliefnav_engine::map::LoadOptions {
            level: level.as_deref(),
            language: lang.as_deref(),
            osm_tags: osm_tags.as_deref(),
        };
        reports.push(check::check_map_file_with(m, &opts, &params, &known));
    }
    let (mut errors, mut warnings) = (0, 0);
    for r in &reports {
        for f in &r.findings {
            errln!("{:?}", miette::Report::new(f.clone()));
        }
        errors += r.error_count();
        warnings += r.warning_count();
    }
    outln!("{errors} errors, {warnings} warnings");
    if errors > 0 {
        code = exit::INPUT;
    }
    Ok(code)
}
