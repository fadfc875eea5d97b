//! Questions that help: when several areas are about as likely, say what tells them apart, so
//! the user can answer with a word instead of an id: "did you mean conference room whitney
//! (209), by the kitchen, or conference room baker (212), the eastern one?".
//!
//! For each candidate the first of: a neighbour that touches it and none of the others (named
//! areas first, corridors never: every room touches the hallway), then the compass direction in
//! which it is the extreme one among the candidates.

use crate::map::Map;

const COMPASS: [(f64, &str); 4] = [
    (0.0, "eastern"),
    (90.0, "northern"),
    (180.0, "western"),
    (270.0, "southern"),
];

/// One hint per candidate (same order), e.g. "by the kitchen" or "the western one".
pub(crate) fn hints(map: &Map, candidates: &[usize], corridors: &[String]) -> Vec<Option<String>> {
    candidates
        .iter()
        .map(|&c| neighbour(map, c, candidates, corridors).or_else(|| side(map, c, candidates)))
        .collect()
}

fn is_corridor(map: &Map, j: usize, corridors: &[String]) -> bool {
    map.areas[j].is_any_of(corridors)
}

fn neighbour(map: &Map, c: usize, candidates: &[usize], corridors: &[String]) -> Option<String> {
    let touches = |a: usize, b: usize| map.touching[a].iter().any(|t| t.0 == b);
    let mut options: Vec<(bool, f64, usize)> = map.touching[c]
        .iter()
        .filter(|t| !candidates.contains(&t.0) && !is_corridor(map, t.0, corridors))
        .filter(|t| candidates.iter().all(|&o| o == c || !touches(o, t.0)))
        .map(|t| (map.areas[t.0].name.is_none(), -t.1, t.0))
        .collect();
    options.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    options.first().map(|&(_, _, j)| {
        let a = &map.areas[j];
        match &a.name {
            Some(n) if !n.is_empty() => format!("by {n}"),
            _ => format!("by the {}", a.label()),
        }
    })
}

fn side(map: &Map, c: usize, candidates: &[usize]) -> Option<String> {
    COMPASS.iter().find_map(|&(angle, word)| {
        let e = map.direction(angle);
        let score = |j: usize| map.areas[j].centroid.coords.dot(&e);
        let mine = score(c);
        let best_other = candidates
            .iter()
            .filter(|&&j| j != c)
            .map(|&j| score(j))
            .fold(f64::NEG_INFINITY, f64::max);
        // Clearly ahead of every other candidate (a metre at least), not a tie.
        (mine > best_other + 1.0).then(|| format!("the {word} one"))
    })
}
