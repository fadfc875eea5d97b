//! Areas named on the command line and in requests: by id, or by the label or name a person
//! reads on the page and in answers.

use beliefnav_engine::map::{Map, MapError};

/// The area `given` names: its id; else the one area whose label ("meeting room yosemite
/// (124)") or name ("yosemite") it is, case and spacing aside. People copy what the page and the
/// answers show, and on IMDF maps the ids are UUIDs nobody types. A name several areas share
/// is an error listing their ids; nothing at all is the usual unknown-id error with its
/// did-you-mean.
#[allow(clippy::result_large_err)] // MapError carries the file text for miette
pub fn resolve(map: &Map, given: &str, what: &str) -> Result<usize, MapError> {
    if let Some(i) = map.index_of(given) {
        return Ok(i);
    }
    let norm = |s: &str| {
        s.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_lowercase()
    };
    let wanted = norm(given);
    if wanted.is_empty() {
        return map.require(given, what);
    }
    let hits: Vec<usize> = (0..map.areas.len())
        .filter(|&i| {
            let a = &map.areas[i];
            norm(&a.label()) == wanted || a.name.as_deref().is_some_and(|n| norm(n) == wanted)
        })
        .collect();
    match hits.as_slice() {
        [] => map.require(given, what),
        [i] => Ok(*i),
        many => {
            let ids: Vec<String> = many
                .iter()
                .take(8)
                .map(|&i| format!("`{}`", map.areas[i].id))
                .collect();
            let more = many.len().saturating_sub(ids.len());
            let more = if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            };
            Err(MapError::invalid(
                format!(
                    "{what} `{given}` names {} areas: {}{more}",
                    many.len(),
                    ids.join(", ")
                ),
                Some("give the id of the one meant".into()),
            ))
        }
    }
}

/// [`resolve`] as the area's id.
#[allow(clippy::result_large_err)]
pub fn resolve_id(map: &Map, given: &str, what: &str) -> Result<String, MapError> {
    resolve(map, given, what).map(|i| map.areas[i].id.clone())
}
