//! `beliefnav eval`: ground one phrase on a map (stages 5-9): the ranked areas, the goal, the
//! plan, the pose, and on request the explanation and a picture of every update.

use std::path::PathBuf;

use beliefnav_engine::plan::Planner;
use beliefnav_engine::Query;
use clap::Args;
use miette::{IntoDiagnostic, Result};

use crate::{areas, emit_raw, interactive, render, QuietPipe, Versioned};

#[allow(clippy::wildcard_imports)]
use super::*;

/// Ground a destination phrase: ranked areas, goal point, plan and the full trace.
#[derive(Args)]
pub(super) struct EvalArgs {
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
}

/// Runs `beliefnav eval`; `Ok` holds the exit code.
pub(super) fn run(args: EvalArgs, max_bytes: Option<u64>) -> Result<i32> {
    let EvalArgs {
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
    } = args;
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
    Ok(status_code(g.status))
}
