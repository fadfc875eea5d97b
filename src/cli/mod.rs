//! The command line: one subcommand per stage (`parse`, `eval`, `bench`, `check`, `gen`) and
//! `serve`/`repl` for robots and people, each in its own file with its arguments and its run
//! function; what several share (loading rules and maps, the matcher flags, exit codes) is here.

mod bench;
mod check;
mod eval;
mod gen;
mod parse;
mod repl;
mod serve;

use std::path::PathBuf;

use beliefnav_engine::map::Map;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{Engine, MatcherChoice};
use clap::{Args, Parser, Subcommand, ValueEnum};
use miette::{Report, Result};

#[derive(Parser)]
#[command(
    name = "beliefnav",
    version,
    about = "Ground natural-language destinations on a map of named areas and plan a path there"
)]
#[command(after_help = EXIT_CODES)]
pub struct Cli {
    #[command(subcommand)]
    command: Cmd,
    /// Largest input file read (rules, map, queries), in bytes [default: 268435456, 256 MiB;
    /// for maps the rule file's `map.max_file_bytes`]
    #[arg(long, global = true, value_name = "BYTES")]
    max_file_bytes: Option<u64>,
}

/// The exit codes, as README documents them.
const EXIT_CODES: &str =
    "Exit codes: 0 ok (or check/parse/bench/gen done), 1 input error, 2 usage error, \
3 no_match, 4 ambiguous, 5 partial, 70 internal error";

/// Process exit codes (README, "Exit codes").
pub mod exit {
    pub const INPUT: i32 = 1;
    pub const NO_MATCH: i32 = 3;
    pub const AMBIGUOUS: i32 = 4;
    pub const PARTIAL: i32 = 5;
    pub const INTERNAL: i32 = 70;
}

/// The exit code of an `eval` answer, by the status's JSON name (so a status added to the
/// engine later needs only a line here).
fn status_code(status: beliefnav_engine::result::Status) -> i32 {
    use beliefnav_engine::result::Status;
    match status {
        Status::Ok => 0,
        Status::NoMatch => exit::NO_MATCH,
        Status::Ambiguous => exit::AMBIGUOUS,
        Status::Partial => exit::PARTIAL,
    }
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum PlannerArg {
    Shortest,
    Dfs,
}

#[derive(Clone, Copy, ValueEnum)]
enum EmbedderArg {
    /// minilm when its model is installed, else lexical (saying so once on stderr)
    Auto,
    /// Exact words, synonyms and typos (no files needed)
    Lexical,
    /// all-MiniLM-L6-v2 word embeddings (run scripts/fetch-model.sh once)
    Minilm,
}

/// How query words are matched to area words.
#[derive(Args)]
struct MatcherArgs {
    /// Word matcher [default: $BELIEFNAV_EMBEDDER, else the rule file's
    /// `matching.default_matcher`]
    #[arg(long, value_enum, env = "BELIEFNAV_EMBEDDER", hide_env = true)]
    embedder: Option<EmbedderArg>,
    /// Folder of the minilm model, or of another sentence model described by its
    /// beliefnav-model.json (scripts/fetch-model.sh --list) [default: $BELIEFNAV_MODEL_DIR,
    /// else ${XDG_CACHE_HOME:-~/.cache}/beliefnav/minilm]
    #[arg(long, value_name = "DIR")]
    model_dir: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Ground a destination phrase: ranked areas, goal point, plan and the full trace.
    Eval(eval::EvalArgs),
    /// Ground phrases typed one per line, asking back when unsure (a blank line ends).
    Repl(repl::ReplArgs),
    /// Validate a map (and optionally a rule file): errors and warnings pointing into the files.
    Check(check::CheckArgs),
    /// Generate a map.
    Gen(gen::GenArgs),
    /// Parse a phrase into its modifier chain, without a map.
    Parse(parse::ParseArgs),
    /// Serve grounding over HTTP: POST /v1/ground, /v1/plan; GET /v1/map, /v1/maps, /v1/health, /metrics, /.
    Serve(serve::ServeCmd),
    /// Ground every query of a JSONL file and report Top-1/Top-5 by number of steps.
    Bench(bench::BenchArgs),
}

/// Runs one command; `Ok` holds the exit code of a command that ran to its end.
pub fn run(cli: Cli) -> Result<i32> {
    let max_bytes = cli.max_file_bytes;
    match cli.command {
        Cmd::Eval(args) => eval::run(args, max_bytes),
        Cmd::Repl(args) => repl::run(args, max_bytes),
        Cmd::Check(args) => check::run(args, max_bytes),
        Cmd::Gen(args) => gen::run(args, max_bytes),
        Cmd::Parse(args) => parse::run(args, max_bytes),
        Cmd::Serve(args) => serve::run(args, max_bytes),
        Cmd::Bench(args) => bench::run(args, max_bytes),
    }
}

/// What `--level`, `--lang` and `--osm-tags` ask of the map loader.
struct MapArgs<'a> {
    level: Option<&'a str>,
    lang: Option<&'a str>,
    osm_tags: Option<&'a std::path::Path>,
}

impl<'a> MapArgs<'a> {
    fn new(level: &'a Option<String>, lang: &'a Option<String>, tags: &'a Option<PathBuf>) -> Self {
        MapArgs {
            level: level.as_deref(),
            lang: lang.as_deref(),
            osm_tags: tags.as_deref(),
        }
    }
}

fn engine(
    rules: &std::path::Path,
    map: &std::path::Path,
    args: MapArgs,
    m: MatcherArgs,
    max_bytes: Option<u64>,
) -> Result<Engine> {
    engine_with(load_rules(rules, max_bytes)?, map, args, m, max_bytes)
}

fn engine_with(
    rules: impl Into<std::sync::Arc<Rules>>,
    map: &std::path::Path,
    args: MapArgs,
    m: MatcherArgs,
    max_bytes: Option<u64>,
) -> Result<Engine> {
    let rules = rules.into();
    let opts = beliefnav_engine::map::LoadOptions {
        level: args.level,
        language: args.lang,
        osm_tags: args.osm_tags,
    };
    let map = Map::load_with(map, &opts, &map_params(&rules, max_bytes))?;
    let choice = match m.embedder {
        Some(EmbedderArg::Lexical) => MatcherChoice::Lexical,
        Some(EmbedderArg::Auto) => MatcherChoice::Auto {
            model_dir: None,
            cache_dir: None,
        },
        Some(EmbedderArg::Minilm) => MatcherChoice::MiniLm {
            model_dir: None,
            cache_dir: None,
        },
        None => MatcherChoice::from_rules(&rules),
    };
    // --model-dir applies to whichever way minilm (or auto) was chosen.
    let choice = choice.with_model_dir(m.model_dir);
    let engine = Engine::build(map, rules, choice)?;
    if let Some(note) = &engine.matcher_note {
        eprintln!("note: {note}");
    }
    Ok(engine)
}

fn load_rules(path: &std::path::Path, max_bytes: Option<u64>) -> Result<Rules> {
    let max = max_bytes.unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES);
    Ok(Rules::load_limited(path, max)?)
}

/// `--at X,Y,HEADING`: three finite numbers.
fn parse_pose(text: &str) -> std::result::Result<beliefnav_engine::Pose, String> {
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| format!("`{text}`: {e}; give X,Y,HEADING, e.g. 12.5,-3,90"))?;
    match parts.as_slice() {
        [x, y, h] if parts.iter().all(|v| v.is_finite()) => Ok(beliefnav_engine::Pose {
            x: *x,
            y: *y,
            heading_deg: *h,
        }),
        _ => Err(format!(
            "`{text}`: give three finite numbers X,Y,HEADING, e.g. 12.5,-3,90"
        )),
    }
}

/// The rule file given, or the built-in rules when none is.
fn rules_or_builtin(path: Option<&std::path::Path>, max_bytes: Option<u64>) -> Result<Rules> {
    match path {
        Some(r) => load_rules(r, max_bytes),
        None => Ok(Rules::builtin()),
    }
}

/// The rule file's map parameters, with `--max-file-bytes` over `map.max_file_bytes`.
fn map_params(rules: &Rules, max_bytes: Option<u64>) -> beliefnav_engine::rules::MapParams {
    let mut p = rules.file.map.clone();
    if let Some(m) = max_bytes {
        p.max_file_bytes = m;
    }
    p
}

/// A failure the matcher met while grounding (its words were then matched lexically only).
fn matcher_failure(engine: &Engine) -> Result<()> {
    match engine.matcher.take_failure() {
        Some(e) => Err(Report::new_boxed(e)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_command_line_is_well_formed() {
        // clap's own checks (unique argument groups and names, valid defaults...) run only
        // when a command is built: this builds every subcommand.
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
