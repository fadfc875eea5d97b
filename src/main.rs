//! The `beliefnav` command line: one subcommand per stage (`parse`, `eval`, `bench`).

mod bench;
mod render;

use std::path::PathBuf;

use beliefnav_engine::map::Map;
use beliefnav_engine::plan::Planner;
use beliefnav_engine::rules::Rules;
use beliefnav_engine::Engine;
use clap::{Parser, Subcommand, ValueEnum};
use miette::{IntoDiagnostic, Result};

#[derive(Parser)]
#[command(name = "beliefnav", version, about = "Ground natural-language destinations on a map of named areas and plan a path there")]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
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
        #[arg(long)]
        level: Option<String>,
        /// Area id to plan from (default: the map's start area)
        #[arg(long)]
        from: Option<String>,
        /// How many ranked areas to show
        #[arg(long)]
        top: Option<usize>,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
        #[arg(long, value_enum, default_value = "shortest")]
        planner: PlannerArg,
    },
    /// Parse a phrase into its modifier chain, without a map.
    Parse {
        rules: PathBuf,
        phrase: String,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Ground every query of a JSONL file and report Top-1/Top-5 by number of steps.
    Bench {
        #[arg(long)]
        rules: PathBuf,
        #[arg(long)]
        map: PathBuf,
        /// One level of an IMDF venue, "BUILDING NAME:LEVEL SHORT NAME"
        #[arg(long)]
        level: Option<String>,
        /// JSONL: {"qid": ..., "text": ..., "target": optional id, "from": optional id}
        queries: PathBuf,
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
}

fn engine(rules: &PathBuf, map: &PathBuf, level: Option<&str>) -> Result<Engine> {
    let rules = Rules::load(rules)?;
    let map = Map::load_level(map, level, &rules.file.map)?;
    Ok(Engine::new(map, rules))
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Cmd::Eval { rules, phrase, map, level, from, top, format, planner } => {
            let mut engine = engine(&rules, &map, level.as_deref())?;
            if let Some(k) = top {
                engine.rules.file.result.top_k = k.max(1);
            }
            let mut g = engine.ground(&phrase)?;
            let planner = match planner {
                PlannerArg::Shortest => Planner::Shortest,
                PlannerArg::Dfs => Planner::Dfs,
            };
            g.plan = engine.plan(&g, from.as_deref(), planner)?;
            match format {
                Format::Json => println!("{}", serde_json::to_string_pretty(&g).into_diagnostic()?),
                Format::Text => print!("{}", render::grounding(&g)),
            }
        }
        Cmd::Parse { rules, phrase, format } => {
            let rules = Rules::load(&rules)?;
            let cmd = rules.grammar.parse(&phrase)?;
            match format {
                Format::Json => println!("{}", serde_json::to_string_pretty(&cmd).into_diagnostic()?),
                Format::Text => print!("{}", render::command(&cmd)),
            }
        }
        Cmd::Bench { rules, map, level, queries, format } => {
            let engine = engine(&rules, &map, level.as_deref())?;
            bench::run(&engine, &queries, format)?;
        }
    }
    Ok(())
}
