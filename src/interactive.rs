//! `eval --interactive` and `beliefnav repl`: when the answer is not `ok`, ask its question and
//! go on with the reply: an option number, an area id, "yes" to a partial answer's guess, or
//! more words, which describe the same place again ("..., the one by the kitchen") and so
//! update the same belief. In the repl the last goal stays in play: "the other one" is not it.

use std::io::{BufRead, Write};

use beliefnav_engine::result::{Grounding, Status};
use beliefnav_engine::{Engine, Query};
use miette::{IntoDiagnostic, Result};

/// At most this many questions per phrase: a user who keeps adding words gets the best answer.
const MAX_ROUNDS: usize = 5;

/// Grounds the query's phrase, asking on `out` and reading replies from `input` until the
/// answer is `ok`, the user stops (an empty line or end of input) or `MAX_ROUNDS` questions
/// were asked. Every turn keeps the query's start, pose, previous answer and plan.
pub fn ground(
    engine: &Engine,
    query: Query<'_>,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<Grounding> {
    let mut text = query.text().unwrap_or_default().to_string();
    let mut g = engine.ground(query)?;
    for _ in 0..MAX_ROUNDS {
        if matches!(g.status, Status::Ok) {
            break;
        }
        let Some(q) = &g.question else { break };
        // Questions quote the phrase: no terminal escape of it gets through.
        writeln!(out, "{}", crate::render::printable_lines(q)).into_diagnostic()?;
        for (k, id) in g.options.iter().enumerate() {
            let label = g
                .top
                .iter()
                .find(|t| &t.id == id)
                .map_or(id.as_str(), |t| &t.label);
            let label = crate::render::printable(label, 200);
            writeln!(out, "  {}. {label}", k + 1).into_diagnostic()?;
        }
        write!(out, "> ").into_diagnostic()?;
        out.flush().into_diagnostic()?;
        let mut reply = String::new();
        if input.read_line(&mut reply).into_diagnostic()? == 0 || reply.trim().is_empty() {
            break;
        }
        let reply = reply.trim();
        let picked = match reply.parse::<usize>() {
            Ok(n) if (1..=g.options.len()).contains(&n) => Some(g.options[n - 1].clone()),
            _ if engine.map.index_of(reply).is_some() => Some(reply.to_string()),
            _ if matches!(
                reply.to_lowercase().as_str(),
                "yes" | "y" | "yes please" | "right"
            ) =>
            {
                g.goal.as_ref().map(|goal| goal.id.clone())
            }
            _ => None,
        };
        match picked {
            // The user named the area: ground its id, which picks exactly it.
            Some(id) => {
                g = engine.ground(query.with_text(&id).previous(None))?;
                g.input = format!("{text} -> {id}");
                break;
            }
            None => {
                text = format!("{text}, {reply}");
                g = engine.ground(query.with_text(&text))?;
            }
        }
    }
    Ok(g)
}

/// `beliefnav repl`: one phrase per line, each grounded interactively; a blank line or end of
/// input ends it.
pub fn repl(
    engine: &Engine,
    from: Option<&str>,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<()> {
    let mut previous: Option<String> = None;
    loop {
        write!(out, "where to? ").into_diagnostic()?;
        out.flush().into_diagnostic()?;
        let mut line = String::new();
        if input.read_line(&mut line).into_diagnostic()? == 0 || line.trim().is_empty() {
            return Ok(());
        }
        let query = Query::new(line.trim())
            .from_opt(from)
            .previous(previous.as_deref());
        let answer = ground(engine, query, input, out);
        if let Ok(Grounding {
            goal: Some(goal), ..
        }) = &answer
        {
            previous = Some(goal.id.clone());
        }
        match answer {
            Ok(g) => match &g.goal {
                Some(goal) => writeln!(
                    out,
                    "goal: {} [{}] p={:.3} ({})",
                    crate::render::printable(&goal.label, 200),
                    crate::render::printable(&goal.id, 200),
                    goal.p,
                    serde_json::to_value(g.status)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_string))
                        .unwrap_or_default()
                )
                .into_diagnostic()?,
                None => writeln!(
                    out,
                    "no goal: {}",
                    crate::render::printable_lines(&g.question.unwrap_or_default())
                )
                .into_diagnostic()?,
            },
            // A phrase that does not parse is reported and the loop goes on.
            Err(e) => writeln!(out, "{e:?}").into_diagnostic()?,
        }
    }
}
