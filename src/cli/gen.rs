//! `beliefnav gen campus`: a synthetic campus map for scaling benchmarks.

use std::path::PathBuf;

use clap::Args;
use miette::{IntoDiagnostic, Result};

use crate::emit_raw;

#[allow(clippy::wildcard_imports)]
use super::*;

/// Generate a map.
#[derive(Args)]
pub(super) struct GenArgs {
    #[command(subcommand)]
    what: GenCmd,
}

#[derive(Subcommand)]
pub(super) enum GenCmd {
    /// A synthetic multi-building, multi-floor campus for scaling benchmarks.
    Campus {
        /// Number of areas (at most 500,000)
        #[arg(long, default_value_t = 10_000,
              value_parser = clap::value_parser!(u64).range(1..=beliefnav_engine::gen::MAX_AREAS as u64))]
        areas: u64,
        /// Floors per building (at most 200)
        #[arg(long, default_value_t = 5,
              value_parser = clap::value_parser!(u64).range(1..=beliefnav_engine::gen::MAX_FLOORS as u64))]
        floors: u64,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output `.ron` map (default: stdout; other extensions are refused)
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// Runs `beliefnav gen`; `Ok` holds the exit code.
/// (`gen` reads no file: `--max-file-bytes` does not apply.)
pub(super) fn run(args: GenArgs, _max_bytes: Option<u64>) -> Result<i32> {
    let GenArgs {
        what:
            GenCmd::Campus {
                areas,
                floors,
                seed,
                output,
            },
    } = args;
    // clap bounds both (gen::MAX_AREAS, gen::MAX_FLOORS), so they fit in usize.
    let (areas, floors) = (areas as usize, floors as usize);
    let least = beliefnav_engine::gen::min_areas(floors);
    // Usage errors (exit 2), like clap's own range checks of the same flags.
    let usage = |message: String| -> ! {
        use clap::CommandFactory;
        Cli::command()
            .error(clap::error::ErrorKind::ValueValidation, message)
            .exit()
    };
    if areas < least {
        usage(format!(
            "`--areas {areas}` is too few for `--floors {floors}`: each floor needs at least {} areas, {least} in all (ask for `--areas {least}` or more, or fewer floors)",
            beliefnav_engine::gen::MIN_PER_FLOOR
        ));
    }
    // gen writes the native RON map; another extension would be a file that lies.
    if let Some(ext) = output
        .as_ref()
        .and_then(|p| p.extension())
        .map(|e| e.to_string_lossy().to_lowercase())
        .filter(|e| e != "ron")
    {
        usage(format!(
            "`gen campus` writes a RON map, not `.{ext}`: name the output e.g. `campus.ron`"
        ));
    }
    let raw = beliefnav_engine::gen::campus(areas, floors, seed);
    let text =
        ron::ser::to_string_pretty(&raw, ron::ser::PrettyConfig::default()).into_diagnostic()?;
    match output {
        Some(path) => std::fs::write(&path, text).map_err(|e| {
            miette::miette!(
                code = "beliefnav::io",
                help = "check the folder exists and is writable",
                "cannot write `{}`: {e}",
                path.display()
            )
        })?,
        None => emit_raw(&text),
    }
    Ok(0)
}
