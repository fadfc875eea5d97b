//! The `beliefnav` command line: one subcommand per stage (`parse`, `eval`, `bench`), and
//! `serve` for robots.

/// `println!` that ends the process quietly when stdout is closed (`beliefnav bench ... | head`)
/// instead of panicking.
macro_rules! outln {
    ($($t:tt)*) => { $crate::emit(&format!($($t)*)) };
}

/// `eprintln!` that never panics: a closed stderr (`2>&-`, `2>&1 | head`) must not turn a
/// diagnostic into a panic, and a panic while printing the panic into an abort.
macro_rules! errln {
    ($($t:tt)*) => { $crate::emit_err(&format!($($t)*)) };
}

mod areas;
mod bench;
mod interactive;
mod render;
mod report;
mod serve;

use std::path::PathBuf;

use beliefnav_engine::check;
use beliefnav_engine::map::Map;
use beliefnav_engine::plan::Planner;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::{Engine, MatcherChoice, Query};
use clap::{Args, Parser, Subcommand, ValueEnum};
use miette::{IntoDiagnostic, Report, Result};

/// The JSON answer of `eval --format json` lives in the engine, shared with the Python package.
pub use beliefnav_engine::pose::Versioned;
pub use beliefnav_engine::result::SCHEMA_VERSION;

#[derive(Parser)]
#[command(
    name = "beliefnav",
    version,
    about = "Ground natural-language destinations on a map of named areas and plan a path there"
)]
#[command(after_help = EXIT_CODES)]
struct Cli {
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
mod exit {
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
    /// Exact words, synonyms and typos (no files needed)
    Lexical,
    /// all-MiniLM-L6-v2 word embeddings (run scripts/fetch-model.sh once)
    Minilm,
}

/// How query words are matched to area words.
#[derive(Args)]
struct MatcherArgs {
    /// Word matcher [default: the rule file's `matching.default_matcher`]
    #[arg(long, value_enum)]
    embedder: Option<EmbedderArg>,
    /// Folder of the minilm model [default: $BELIEFNAV_MODEL_DIR, else
    /// ${XDG_CACHE_HOME:-~/.cache}/beliefnav/minilm]
    #[arg(long, value_name = "DIR")]
    model_dir: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Ground a destination phrase: ranked areas, goal point, plan and the full trace.
    Eval {
        /// Rule file (RON), e.g. rules/default.ron
        rules: PathBuf,
        /// The destination phrase, e.g. "the meeting room near the north exit"
        phrase: String,
        /// Map file: .ron, .geojson/.json, .osm, or an IMDF folder
        #[arg(long)]
        map: PathBuf,
        /// One level of an IMDF venue, "BUILDING NAME:LEVEL SHORT NAME" (default: all levels)
        #[arg(long, allow_hyphen_values = true)]
        level: Option<String>,
        /// Preferred language of IMDF labels and OSM names, e.g. "en" (default), "de" or "ru"
        #[arg(long)]
        lang: Option<String>,
        /// OSM tag table (RON) to use instead of the built-in rules/osm.ron
        #[arg(long, value_name = "FILE")]
        osm_tags: Option<PathBuf>,
        /// Area to plan from, by id or by label or name (default: the map's start area)
        #[arg(long)]
        from: Option<String>,
        /// How many ranked areas to show
        #[arg(long)]
        top: Option<usize>,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        #[arg(long, value_enum, default_value = "shortest")]
        planner: PlannerArg,
        /// Also write an SVG: one panel per belief update (the belief before and after it),
        /// then the final belief with the goal and the plan
        #[arg(long, value_name = "OUT.svg")]
        svg: Option<PathBuf>,
        /// Also say in plain words why the goal won (after the text; in `explanation` with
        /// `--format json`)
        #[arg(long)]
        explain: bool,
        /// When the answer is not `ok`, ask its question on stderr and go on with the reply
        /// from stdin (an option number, an id, "yes", or more words)
        #[arg(long)]
        interactive: bool,
        /// The robot's pose, `X,Y,HEADING` in map metres and degrees counter-clockwise from the
        /// map's +x axis: the frame of "on your left", "in front of you"
        #[arg(long, value_name = "X,Y,HEADING", allow_hyphen_values = true, value_parser = parse_pose)]
        at: Option<beliefnav_engine::Pose>,
        #[command(flatten)]
        matcher: MatcherArgs,
    },
    /// Ground phrases typed one per line, asking back when unsure (a blank line ends).
    Repl {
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
    },
    /// Validate a map (and optionally a rule file): errors and warnings pointing into the files.
    Check {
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
    },
    /// Generate a map.
    Gen {
        #[command(subcommand)]
        what: GenCmd,
    },
    /// Parse a phrase into its modifier chain, without a map.
    Parse {
        rules: PathBuf,
        phrase: String,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Serve grounding over HTTP: POST /v1/ground, /v1/plan; GET /v1/map, /v1/health, /metrics, /.
    Serve {
        #[command(flatten)]
        args: serve::ServeArgs,
        #[command(flatten)]
        matcher: MatcherArgs,
    },
    /// Ground every query of a JSONL file and report Top-1/Top-5 by number of steps.
    #[command(args_conflicts_with_subcommands = true)]
    Bench {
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
        /// Longest line of the query file, in bytes
        #[arg(long, default_value_t = 65_536, value_name = "BYTES")]
        max_line_bytes: usize,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        #[command(flatten)]
        matcher: MatcherArgs,
    },
}

#[derive(Subcommand)]
enum GenCmd {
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

#[derive(Subcommand)]
enum BenchCmd {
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
        Some(EmbedderArg::Minilm) => MatcherChoice::MiniLm {
            model_dir: None,
            cache_dir: None,
        },
        None => MatcherChoice::from_rules(&rules),
    };
    // --model-dir applies to whichever way minilm was chosen.
    let choice = match choice {
        MatcherChoice::MiniLm { cache_dir, .. } => MatcherChoice::MiniLm {
            model_dir: m.model_dir,
            cache_dir,
        },
        MatcherChoice::Lexical => MatcherChoice::Lexical,
    };
    Ok(Engine::build(map, rules, choice)?)
}

/// The rules of the last build with the text they were compiled from: every engine `serve`
/// builds while the rule file's text stays the same shares one compiled rule set.
#[derive(Default)]
struct RulesCache(std::sync::Mutex<Option<(String, std::sync::Arc<Rules>)>>);

impl RulesCache {
    fn get(&self, path: &std::path::Path, max_bytes: Option<u64>) -> Result<std::sync::Arc<Rules>> {
        let max = max_bytes.unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES);
        let text = Rules::read_text(path, max)?;
        let mut slot = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((seen, rules)) = slot.as_ref() {
            if *seen == text {
                return Ok(rules.clone());
            }
        }
        let rules = std::sync::Arc::new(Rules::from_str(&text, &path.display().to_string())?);
        *slot = Some((text, rules.clone()));
        Ok(rules)
    }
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

fn main() {
    report::install();
    std::panic::set_hook(Box::new(|info| {
        errln!(
            "Error: beliefnav::internal\n\n  × internal error: {info}\n  help: this is a bug in beliefnav; please report it with the command line and the input files"
        );
    }));
    let cli = Cli::parse();
    let code = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli))) {
        Ok(Ok(code)) => code,
        Ok(Err(report)) => {
            errln!("Error: {report:?}");
            let internal = report
                .code()
                .is_some_and(|c| c.to_string() == "beliefnav::grammar::compile");
            if internal {
                exit::INTERNAL
            } else {
                exit::INPUT
            }
        }
        Err(_) => exit::INTERNAL,
    };
    std::process::exit(code);
}

/// Runs one command; `Ok` holds the exit code of a command that ran to its end.
fn run(cli: Cli) -> Result<i32> {
    let max_bytes = cli.max_file_bytes;
    let mut code = 0;
    match cli.command {
        Cmd::Eval {
            rules,
            phrase,
            map,
            level,
            lang,
            osm_tags,
            from,
            top,
            format,
            planner,
            svg,
            interactive,
            explain,
            at,
            matcher,
        } => {
            let mut engine = engine(
                &rules,
                &map,
                MapArgs::new(&level, &lang, &osm_tags),
                matcher,
                max_bytes,
            )?;
            if let Some(k) = top {
                std::sync::Arc::make_mut(&mut engine.rules)
                    .file
                    .result
                    .top_k = k.max(1);
            }
            let from = match &from {
                Some(f) => Some(areas::resolve_id(&engine.map, f, "--from")?),
                None => None,
            };
            let planner = match planner {
                PlannerArg::Shortest => Planner::Shortest,
                PlannerArg::Dfs => Planner::Dfs,
            };
            let mut query = Query::new(&phrase)
                .from_opt(from.as_deref())
                .at_opt(at)
                .plan(planner);
            // Each step's full belief is kept only for the SVG's panels and the explanation.
            if svg.is_some() || explain {
                query = query.keep_steps();
            }
            let g = if interactive {
                let stdin = std::io::stdin();
                let mut input = stdin.lock();
                let mut err = QuietPipe(std::io::stderr());
                interactive::ground(&engine, query, &mut input, &mut err)?
            } else {
                engine.ground(query)?
            };
            matcher_failure(&engine)?;
            let steps = &g.step_beliefs;
            if let Some(path) = &svg {
                let picture = beliefnav_engine::render::svg_steps(&engine.map, &g, steps, 1200.0);
                std::fs::write(path, picture).map_err(|e| {
                    miette::miette!(
                        code = "beliefnav::io",
                        help = "check the folder exists and is writable",
                        "cannot write `{}`: {e}",
                        path.display()
                    )
                })?;
            }
            let why = explain.then(|| beliefnav_engine::explain::explain(&engine.map, &g, steps));
            match format {
                Format::Json => {
                    let mut out = Versioned::new(&g, why.as_deref());
                    let frame = beliefnav_engine::pose::Frame::default();
                    out.pose = beliefnav_engine::pose::goal_pose(&engine.map, &g, &frame);
                    outln!("{}", serde_json::to_string_pretty(&out).into_diagnostic()?);
                }
                Format::Text => {
                    // The phrase and the map's labels are echoed: never a terminal escape.
                    emit_raw(&render::printable_lines(&render::grounding(&g)));
                    if let Some(why) = &why {
                        emit_raw(&render::printable_lines(&format!("why:\n{why}")));
                    }
                }
            }
            code = status_code(g.status);
        }
        Cmd::Repl {
            rules,
            map,
            level,
            lang,
            from,
            matcher,
        } => {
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
        }
        Cmd::Check {
            map,
            level,
            lang,
            osm_tags,
            rules,
        } => {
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
        }
        Cmd::Gen {
            what:
                GenCmd::Campus {
                    areas,
                    floors,
                    seed,
                    output,
                },
        } => {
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
            let text = ron::ser::to_string_pretty(&raw, ron::ser::PrettyConfig::default())
                .into_diagnostic()?;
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
        }
        Cmd::Parse {
            rules,
            phrase,
            format,
        } => {
            let rules = load_rules(&rules, max_bytes)?;
            let cmd = rules.grammar.parse(&phrase)?;
            match format {
                Format::Json => outln!("{}", serde_json::to_string_pretty(&cmd).into_diagnostic()?),
                Format::Text => emit_raw(&render::printable_lines(&render::command(&cmd))),
            }
        }
        Cmd::Serve { args, matcher } => {
            let MatcherArgs {
                embedder,
                model_dir,
            } = matcher;
            // Called again on every reload, with the same matcher flags; rules whose text did
            // not change are not compiled again (a reload of the map alone).
            let cache = RulesCache::default();
            serve::run(
                args,
                Box::new(move |s: &serve::Source| {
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
        }
        Cmd::Bench {
            synth:
                Some(BenchCmd::Synth {
                    map,
                    rules,
                    k,
                    seed,
                    format,
                }),
            ..
        } => {
            let rules = rules_or_builtin(rules.as_deref(), max_bytes)?;
            let map = Map::load(&map, &map_params(&rules, max_bytes))?;
            // clap bounds k by synth::MAX_K.
            bench::synth(&Engine::new(map, rules), k as usize, seed, format)?;
        }
        Cmd::Bench {
            synth: None,
            rules,
            map,
            level,
            lang,
            osm_tags,
            queries,
            format,
            matcher,
            timing,
            max_line_bytes,
        } => {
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
            let limits = bench::Limits {
                max_file_bytes: max_bytes
                    .unwrap_or(beliefnav_engine::limits::DEFAULT_MAX_FILE_BYTES),
                max_line_bytes,
            };
            bench::run(&engine, &queries, format, timing, &limits)?;
            matcher_failure(&engine)?;
        }
    }
    Ok(code)
}

/// Writes one line to stdout; a closed pipe ends the process with success.
pub fn emit(line: &str) {
    emit_raw(&format!("{line}\n"));
}

fn emit_raw(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        errln!("beliefnav: cannot write output: {e}");
        std::process::exit(exit::INPUT);
    }
}

/// A terminal stream whose reader went away (`beliefnav repl | head`): the process ends quietly
/// with success, as [`emit`] does, instead of reporting "broken pipe" as an input error.
struct QuietPipe<W>(W);

impl<W: std::io::Write> std::io::Write for QuietPipe<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        quiet(self.0.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        quiet(self.0.flush())
    }
}

fn quiet<T>(r: std::io::Result<T>) -> std::io::Result<T> {
    match r {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        r => r,
    }
}

/// Writes one line to stderr. A stderr that cannot be written to is ignored: the exit code
/// still tells the outcome, and there is nowhere left to say more.
pub fn emit_err(line: &str) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = err
        .write_all(line.as_bytes())
        .and_then(|_| err.write_all(b"\n"))
        .and_then(|_| err.flush());
}

#[cfg(test)]
mod tests {
    use super::RulesCache;

    #[test]
    fn unchanged_rules_are_shared_and_an_edit_compiles_anew() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rules.ron");
        let text = std::fs::read_to_string("rules/default.ron").unwrap();
        std::fs::write(&path, &text).unwrap();
        let cache = RulesCache::default();
        let a = cache.get(&path, None).unwrap();
        let b = cache.get(&path, None).unwrap();
        assert!(
            std::sync::Arc::ptr_eq(&a, &b),
            "a reload of the map alone keeps the rules"
        );
        std::fs::write(&path, text.replacen("\"near\": 1.0", "\"near\": 0.9", 1)).unwrap();
        let c = cache.get(&path, None).unwrap();
        assert!(!std::sync::Arc::ptr_eq(&a, &c), "an edit is compiled");
        assert_eq!(c.file.vocabulary.proximity["near"], 0.9);
        // A broken edit is an error, and the good text after it is compiled again.
        std::fs::write(&path, "(").unwrap();
        assert!(cache.get(&path, None).is_err());
        std::fs::write(&path, &text).unwrap();
        assert_eq!(
            cache.get(&path, None).unwrap().file.vocabulary.proximity["near"],
            1.0
        );
    }
}
