//! Grounding a phrase with the engine as a library, without the CLI:
//! `cargo run --example ground -- "the printer to the west of the golden gate meeting room"`

use beliefnav_engine::{map::Map, plan::Planner, rules::Rules, Engine};

fn main() -> miette::Result<()> {
    let phrase = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "the meeting room near the north exit".into());
    let rules = Rules::load("rules/default.ron".as_ref())?;
    let map = Map::load("maps/office.ron".as_ref(), &rules.file.map)?;
    let engine = Engine::new(map, rules);
    let mut g = engine.ground(&phrase)?;
    g.plan = engine.plan(&g, None, Planner::Shortest)?;
    match (&g.goal, &g.plan) {
        (Some(goal), Some(plan)) => println!(
            "{} -> {} via {}",
            phrase,
            goal.label,
            plan.areas.join(" > ")
        ),
        (Some(goal), None) => println!("{} -> {}", phrase, goal.label),
        _ => println!("{phrase}: {}", g.question.unwrap_or_default()),
    }
    Ok(())
}
