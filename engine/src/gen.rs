//! Synthetic campuses for scaling tests and benchmarks.
//!
//! [`campus`] lays out a grid of buildings; every floor of a building is a rectangle tiled
//! exactly (walls shared, nothing overlapping, no gaps) by:
//!
//! ```text
//!   y ^  +-----+---------------------------------------+
//!     |  | kit | row 2k-1: rooms opening south         |
//!     |  +-----+------------+------------+-------------+
//!     |  |         corridor k-1, in m segments         |
//!     |  +-----+------------+------------+-------------+
//!     |  |     | row 2k-2: rooms opening north         |
//!     |  |spine+---------------------------------------+
//!     |  |     | row 2k-3: rooms opening south         |
//!     |  +-----+---------------------------------------+
//!     |  ...                                                 (k corridors, 2k rows)
//!     |  +-----+---------------------------------------+
//!     |  |         corridor 0                          |   exits west and east of corridor 0
//!     |  +-----+---------------------------------------+   on the ground floor
//!     |  |stair| row 0: rooms opening north            |
//!     |  +-----+---------------------------------------+--> x
//! ```
//!
//! Rooms get ids `B3-2-217` (building 3, floor 2, room 217) and the alias `3-217`; room
//! numbers are unique per building. Some meeting rooms carry a two-word name ("amber falcon"),
//! unique on the campus. Doors join every room to the corridor segment it opens onto, the
//! segments of a corridor to each other, the spine segments to the corridors, the stairs of
//! consecutive floors, and the exits of neighbouring buildings (a campus path).
//!
//! All coordinates are multiples of 0.5 m, so shared walls are exactly equal in `f64`.
//! The total number of areas is `areas` exactly, for any `areas >= 7 * floors`.

use crate::map::raw::{Pt, RawArea, RawMap};
use crate::rng::Rng;

/// Depth of a room row, metres.
const DEPTH: f64 = 6.0;
/// Width of a corridor, metres.
const CORRIDOR: f64 = 2.5;
/// Width of the west column (stairs, spine corridor, kitchenette).
const SPINE: f64 = 3.0;
/// Least width of the working area that closes every row (it absorbs the row's slack).
const MIN_FILL: f64 = 8.0;
/// Open ground between buildings.
const STREET: f64 = 24.0;
/// Areas per floor the layout aims at; the number of buildings follows from it.
const PER_FLOOR: usize = 100;
/// Areas per corridor, roughly: sets the number of corridors per floor.
const PER_CORRIDOR: usize = 35;
/// Rooms of one row per corridor segment, roughly.
const ROOMS_PER_SEGMENT: usize = 4;

/// (subcategory, category, draw weight, least width, greatest width) of the rooms in a row.
const KINDS: &[(&str, &str, u64, f64, f64)] = &[
    ("office", "room", 38, 3.5, 5.0),
    ("meeting room", "room", 15, 5.0, 8.0),
    ("phone room", "room", 10, 2.0, 3.0),
    ("working area", "area", 8, 8.0, 14.0),
    ("kitchen", "room", 5, 4.0, 6.0),
    ("restroom", "room", 7, 3.0, 4.0),
    ("printer", "area", 5, 2.0, 2.5),
    ("lab", "room", 12, 6.0, 10.0),
];
const WORKING_AREA: usize = 3;

/// First and second words of meeting-room names: no word is in the grammar's vocabulary, a
/// synonym, a plural, or one edit away from another word of the lists.
const FIRST: &[&str] = &[
    "amber", "azure", "coral", "crimson", "copper", "ivory", "jade", "indigo", "scarlet", "violet",
    "cobalt", "bronze", "ruby", "onyx", "pearl", "sable", "umber", "olive", "maple", "cedar",
    "birch", "aspen", "willow", "juniper", "sage", "saffron", "topaz", "opal", "garnet", "granite",
    "marble", "quartz", "silver", "golden", "russet", "hazel", "lilac", "orchid", "cyan", "ochre",
];
const SECOND: &[&str] = &[
    "falcon", "heron", "otter", "lynx", "badger", "raven", "bison", "marten", "osprey", "puma",
    "condor", "ibex", "cougar", "jaguar", "pelican", "magpie", "gecko", "panda", "tapir", "beaver",
    "ferret", "finch", "kestrel", "moose", "orca", "wombat", "koala", "lemur", "marmot", "egret",
    "stork", "viper", "cobra", "python", "coyote", "dingo", "hyena", "okapi", "quokka", "toucan",
];

/// One floor before placement: the rooms of each row as (kind, width); each row's last room is
/// the working area that fills it, its width set once the building's width is known.
struct FloorPlan {
    rows: Vec<Vec<(usize, f64)>>,
    exits: bool,
}

/// One building: `k` corridors of `m` segments on every floor.
struct BuildingPlan {
    k: usize,
    m: usize,
    floors: Vec<FloorPlan>,
    width: f64,
    height: f64,
}

/// Most areas the CLI asks [`campus`] for: the default `map.max_areas`, so that what `gen`
/// writes (about 210 MB of RON) loads.
pub const MAX_AREAS: usize = 500_000;
/// Most floors per building the CLI asks [`campus`] for.
pub const MAX_FLOORS: usize = 200;
/// Fewest areas a floor of [`campus`] has (a corridor, rooms, stairs, an exit...): below
/// `MIN_PER_FLOOR * floors` areas the campus is larger than asked.
pub const MIN_PER_FLOOR: usize = 7;

/// The fewest areas [`campus`] can make exactly for `floors` floors.
pub fn min_areas(floors: usize) -> usize {
    MIN_PER_FLOOR * floors.max(1)
}

/// A deterministic synthetic campus of `areas` areas (exactly, when `areas >= 7 * floors`)
/// on `floors` floors per building; buildings are added as needed for about
/// 100 areas a floor.
pub fn campus(areas: usize, floors: usize, seed: u64) -> RawMap {
    let floors = floors.max(1);
    let mut rng = Rng(seed ^ 0x6265_6c69_6566_6e61); // "beliefna"
    let n_buildings = ((areas as f64 / (floors * PER_FLOOR) as f64).round() as usize).max(1);
    let n_floors = n_buildings * floors;
    let (base, rem) = (areas / n_floors, areas % n_floors);
    let target = |b: usize, f: usize| base + usize::from(b * floors + f < rem);

    let mut plans = Vec::with_capacity(n_buildings);
    for b in 0..n_buildings {
        let targets: Vec<usize> = (0..floors).map(|f| target(b, f)).collect();
        plans.push(plan_building(&targets, &mut rng));
    }

    // Meeting-room names, drawn without replacement from every pair of words.
    let mut names: Vec<(usize, usize)> = (0..FIRST.len())
        .flat_map(|i| (0..SECOND.len()).map(move |j| (i, j)))
        .collect();
    for i in (1..names.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        names.swap(i, j);
    }

    let pitch_x = plans.iter().map(|p| p.width).fold(0.0, f64::max) + STREET;
    let pitch_y = plans.iter().map(|p| p.height).fold(0.0, f64::max) + STREET;
    let cols = (n_buildings as f64).sqrt().ceil() as usize;
    let mut out = RawMap {
        robot_frame: None,
        name: format!("synthetic campus: {n_buildings} buildings x {floors} floors, seed {seed}"),
        north: 90.0,
        georef: None,
        start: Some("B1-exit-w".into()),
        areas: Vec::with_capacity(areas),
        doors: Vec::new(),
    };
    for (b, plan) in plans.iter().enumerate() {
        let origin = ((b % cols) as f64 * pitch_x, (b / cols) as f64 * pitch_y);
        build(&mut out, plan, b + 1, origin, &mut names, &mut rng);
        // Campus paths: to the west neighbour, or for the first of a grid row, to the building south.
        let id = b + 1;
        if b % cols > 0 {
            out.doors
                .push((format!("B{id}-exit-w"), format!("B{}-exit-e", id - 1)));
        } else if b >= cols {
            out.doors
                .push((format!("B{id}-exit-w"), format!("B{}-exit-w", id - cols)));
        }
    }
    out
}

/// Chooses corridors, segments and rooms so that floor `f` has `targets[f]` areas.
fn plan_building(targets: &[usize], rng: &mut Rng) -> BuildingPlan {
    let avg = targets.iter().sum::<usize>() as f64 / targets.len() as f64;
    let mut k = ((avg / PER_CORRIDOR as f64).round() as usize).max(1);
    // Fixed areas per floor: k*m corridor segments, k-1 spine segments, stairs, kitchenette, exits.
    let fixed = |k: usize, m: usize, exits: bool| k * m + (k - 1) + 2 + if exits { 2 } else { 0 };
    let (m, rooms) = loop {
        let per_row = (avg - (k + 2) as f64) / (2 * k) as f64;
        let m = ((per_row / ROOMS_PER_SEGMENT as f64).ceil() as usize).max(1);
        let rooms: Vec<usize> = targets
            .iter()
            .enumerate()
            .map(|(f, &t)| t.saturating_sub(fixed(k, m, f == 0)))
            .collect();
        if k == 1 || rooms.iter().all(|&r| r >= 2 * k) {
            break (
                m,
                rooms.into_iter().map(|r| r.max(2 * k)).collect::<Vec<_>>(),
            );
        }
        k -= 1;
    };
    let floors: Vec<FloorPlan> = rooms
        .iter()
        .enumerate()
        .map(|(f, &r)| {
            let n_rows = 2 * k;
            let rows = (0..n_rows)
                .map(|row| {
                    let n = r / n_rows + usize::from(row < r % n_rows);
                    let mut v: Vec<(usize, f64)> = (0..n - 1).map(|_| draw_room(rng)).collect();
                    v.push((WORKING_AREA, 0.0));
                    v
                })
                .collect();
            FloorPlan {
                rows,
                exits: f == 0,
            }
        })
        .collect();
    let longest = floors
        .iter()
        .flat_map(|f| f.rows.iter())
        .map(|row| row[..row.len() - 1].iter().map(|r| r.1).sum::<f64>())
        .fold(0.0, f64::max);
    let width = SPINE + longest + MIN_FILL;
    let height = 2.0 * k as f64 * DEPTH + k as f64 * CORRIDOR;
    BuildingPlan {
        k,
        m,
        floors,
        width,
        height,
    }
}

fn draw_room(rng: &mut Rng) -> (usize, f64) {
    let total: u64 = KINDS.iter().map(|k| k.2).sum();
    let mut x = rng.below(total);
    let kind = KINDS.iter().position(|k| {
        if x < k.2 {
            true
        } else {
            x -= k.2;
            false
        }
    });
    let kind = kind.unwrap_or(0);
    (kind, rng.half_steps(KINDS[kind].3, KINDS[kind].4))
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Pt> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
}

fn area(id: String, category: &str, subcategory: &str, level: &str, polygon: Vec<Pt>) -> RawArea {
    let mut a = RawArea::new(id, category, polygon);
    a.subcategory = Some(subcategory.into());
    a.level = Some(level.into());
    a
}

/// Lays out one building at `origin` and appends its areas and doors.
fn build(
    out: &mut RawMap,
    plan: &BuildingPlan,
    b: usize,
    (ox, oy): (f64, f64),
    names: &mut Vec<(usize, usize)>,
    rng: &mut Rng,
) {
    let (k, m, w) = (plan.k, plan.m, plan.width);
    // y ranges of the rows and corridors, bottom to top.
    let mut rows_y = Vec::with_capacity(2 * k);
    let mut corr_y = Vec::with_capacity(k);
    let mut y = oy;
    rows_y.push((y, y + DEPTH));
    y += DEPTH;
    for j in 0..k {
        corr_y.push((y, y + CORRIDOR));
        y += CORRIDOR;
        rows_y.push((y, y + DEPTH));
        y += DEPTH;
        if j + 1 < k {
            rows_y.push((y, y + DEPTH));
            y += DEPTH;
        }
    }
    // Segment boundaries along x, on the half-metre grid.
    let seg_x: Vec<f64> = (0..=m)
        .map(|s| ox + (w * s as f64 / m as f64 * 2.0).round() / 2.0)
        .collect();
    let segment_at = |x: f64| seg_x.windows(2).position(|p| x < p[1]).unwrap_or(m - 1);
    let most_rooms = plan
        .floors
        .iter()
        .map(|f| f.rows.iter().map(Vec::len).sum::<usize>() + 1)
        .max()
        .unwrap_or(1);
    let digits = most_rooms.to_string().len().max(2);

    for (fi, floor) in plan.floors.iter().enumerate() {
        let f = fi + 1;
        let level = format!("B{b}:{f}");
        let pre = format!("B{b}-{f}");
        let corr_id = |j: usize, s: usize| format!("{pre}-c{}-{}", j + 1, s + 1);
        for (j, &(y0, y1)) in corr_y.iter().enumerate() {
            for s in 0..m {
                out.areas.push(area(
                    corr_id(j, s),
                    "corridor",
                    "corridor",
                    &level,
                    rect(seg_x[s], y0, seg_x[s + 1], y1),
                ));
                if s > 0 {
                    out.doors.push((corr_id(j, s - 1), corr_id(j, s)));
                }
            }
        }
        for j in 0..k - 1 {
            let id = format!("{pre}-v{}", j + 1);
            out.areas.push(area(
                id.clone(),
                "corridor",
                "corridor",
                &level,
                rect(ox, corr_y[j].1, ox + SPINE, corr_y[j + 1].0),
            ));
            out.doors.push((id.clone(), corr_id(j, 0)));
            out.doors.push((id, corr_id(j + 1, 0)));
        }
        let stairs = format!("{pre}-stairs");
        out.areas.push(area(
            stairs.clone(),
            "stairs",
            "stairs",
            &level,
            rect(ox, rows_y[0].0, ox + SPINE, rows_y[0].1),
        ));
        out.doors.push((stairs.clone(), corr_id(0, 0)));
        if f > 1 {
            out.doors.push((format!("B{b}-{}-stairs", f - 1), stairs));
        }
        if floor.exits {
            let (y0, y1) = corr_y[0];
            let mut west = area(
                format!("B{b}-exit-w"),
                "exit",
                "exit",
                &level,
                rect(ox - 1.0, y0, ox, y1),
            );
            west.name = Some("west exit".into());
            let mut east = area(
                format!("B{b}-exit-e"),
                "exit",
                "exit",
                &level,
                rect(ox + w, y0, ox + w + 1.0, y1),
            );
            east.name = Some("east exit".into());
            out.doors.push((west.id.clone(), corr_id(0, 0)));
            out.doors.push((east.id.clone(), corr_id(0, m - 1)));
            out.areas.push(west);
            out.areas.push(east);
        }

        let mut seq = 0usize;
        let mut room = |kind: usize, polygon: Vec<Pt>, corridor: String, out: &mut RawMap| {
            seq += 1;
            let number = format!("{f}{seq:0digits$}");
            let (sub, cat, ..) = KINDS[kind];
            let mut a = area(format!("{pre}-{number}"), cat, sub, &level, polygon);
            a.aliases.push(format!("{b}-{number}"));
            if sub == "meeting room" && rng.chance(0.7) {
                if let Some((i, j)) = names.pop() {
                    a.name = Some(format!("{} {}", FIRST[i], SECOND[j]));
                }
            }
            out.doors.push((a.id.clone(), corridor));
            out.areas.push(a);
        };
        // The kitchenette in the north-west corner opens onto the last corridor.
        let (y0, y1) = rows_y[2 * k - 1];
        room(4, rect(ox, y0, ox + SPINE, y1), corr_id(k - 1, 0), out);
        for (r, rooms) in floor.rows.iter().enumerate() {
            let (y0, y1) = rows_y[r];
            let j = if r % 2 == 0 { r / 2 } else { (r - 1) / 2 };
            let mut x = ox + SPINE;
            for (n, &(kind, width)) in rooms.iter().enumerate() {
                let x1 = if n + 1 == rooms.len() {
                    ox + w
                } else {
                    x + width
                };
                let corridor = corr_id(j, segment_at((x + x1) / 2.0));
                room(kind, rect(x, y0, x1, y1), corridor, out);
                x = x1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::{HashMap, HashSet, VecDeque};

    use super::*;
    use crate::map::Map;
    use crate::rules::MapParams;

    #[test]
    fn deterministic_for_a_seed() {
        assert_eq!(campus(600, 3, 7), campus(600, 3, 7));
        assert_ne!(campus(600, 3, 7), campus(600, 3, 8));
    }

    #[test]
    fn count_close_to_target() {
        for (n, floors) in [
            (7, 1),
            (35, 5),
            (84, 1),
            (250, 2),
            (1000, 5),
            (3333, 4),
            (10_000, 5),
            (20_000, 8),
        ] {
            let got = campus(n, floors, 3).areas.len();
            assert!(
                (got as f64 - n as f64).abs() <= 0.02 * n as f64,
                "{n} areas on {floors} floors: got {got}"
            );
            assert_eq!(got, n, "exact for n >= 7 * floors");
        }
    }

    #[test]
    fn loads_and_doors_join_touching_areas() {
        let raw = campus(1000, 5, 1);
        let map = Map::from_raw(raw.clone(), &MapParams::default()).expect("campus validates");
        assert_eq!(map.len(), raw.areas.len());
        // Every door inside a floor is a shared wall; stairs and campus paths join other levels.
        for (a, b) in &raw.doors {
            let (i, j) = (map.index_of(a).unwrap(), map.index_of(b).unwrap());
            if map.same_level(i, j) && !a.contains("exit") {
                assert!(
                    map.touching[i].iter().any(|t| t.0 == j && t.1 >= 0.5),
                    "door {a} - {b} is not a shared wall"
                );
            }
        }
    }

    #[test]
    fn floors_are_tiled_exactly() {
        let raw = campus(1000, 3, 5);
        let mut by_level: HashMap<&str, Vec<(f64, f64, f64, f64)>> = HashMap::new();
        for a in raw.areas.iter().filter(|a| a.category != "exit") {
            let xs = a.polygon.iter().map(|p| p.0);
            let ys = a.polygon.iter().map(|p| p.1);
            let r = (
                xs.clone().fold(f64::INFINITY, f64::min),
                ys.clone().fold(f64::INFINITY, f64::min),
                xs.fold(f64::NEG_INFINITY, f64::max),
                ys.fold(f64::NEG_INFINITY, f64::max),
            );
            by_level
                .entry(a.level.as_deref().unwrap())
                .or_default()
                .push(r);
        }
        assert_eq!(
            by_level.len(),
            raw.areas
                .iter()
                .map(|a| a.level.clone())
                .collect::<HashSet<_>>()
                .len()
        );
        for (level, rects) in by_level {
            for (n, a) in rects.iter().enumerate() {
                for b in &rects[n + 1..] {
                    let overlap = (a.2.min(b.2) - a.0.max(b.0)).max(0.0)
                        * (a.3.min(b.3) - a.1.max(b.1)).max(0.0);
                    assert_eq!(overlap, 0.0, "{level}: {a:?} overlaps {b:?}");
                }
            }
            // No overlap and the surfaces add up to the bounding box: the floor is tiled.
            let lo = rects.iter().fold((f64::INFINITY, f64::INFINITY), |l, r| {
                (l.0.min(r.0), l.1.min(r.1))
            });
            let hi = rects
                .iter()
                .fold((f64::NEG_INFINITY, f64::NEG_INFINITY), |h, r| {
                    (h.0.max(r.2), h.1.max(r.3))
                });
            let sum: f64 = rects.iter().map(|r| (r.2 - r.0) * (r.3 - r.1)).sum();
            assert!(
                (sum - (hi.0 - lo.0) * (hi.1 - lo.1)).abs() < 1e-6,
                "{level}: gaps in the floor"
            );
        }
    }

    #[test]
    fn every_area_reachable_through_doors() {
        let raw = campus(1000, 5, 1);
        let index: HashMap<&str, usize> = raw
            .areas
            .iter()
            .enumerate()
            .map(|(i, a)| (a.id.as_str(), i))
            .collect();
        let mut adj = vec![Vec::new(); raw.areas.len()];
        for (a, b) in &raw.doors {
            let (i, j) = (index[a.as_str()], index[b.as_str()]);
            adj[i].push(j);
            adj[j].push(i);
        }
        let mut seen = vec![false; raw.areas.len()];
        let mut queue = VecDeque::from([0]);
        seen[0] = true;
        while let Some(i) = queue.pop_front() {
            for &j in &adj[i] {
                if !std::mem::replace(&mut seen[j], true) {
                    queue.push_back(j);
                }
            }
        }
        let lost: Vec<&str> = raw
            .areas
            .iter()
            .zip(&seen)
            .filter(|(_, s)| !**s)
            .map(|(a, _)| a.id.as_str())
            .collect();
        assert!(
            lost.is_empty(),
            "{} areas unreachable, e.g. {:?}",
            lost.len(),
            &lost[..lost.len().min(5)]
        );
    }

    #[test]
    fn names_and_numbers_are_unique() {
        let raw = campus(10_000, 5, 2);
        let mut names = HashSet::new();
        let mut aliases = HashSet::new();
        for a in &raw.areas {
            if let Some(n) = &a.name {
                assert!(
                    a.category == "exit" || names.insert(n.clone()),
                    "name {n} twice"
                );
            }
            for al in &a.aliases {
                assert!(aliases.insert(al.clone()), "alias {al} twice");
            }
        }
        assert!(
            names.len() > 500,
            "only {} named meeting rooms",
            names.len()
        );
        for sub in [
            "meeting room",
            "phone room",
            "office",
            "kitchen",
            "restroom",
            "printer",
            "working area",
            "lab",
        ] {
            assert!(
                raw.areas
                    .iter()
                    .any(|a| a.subcategory.as_deref() == Some(sub)),
                "no {sub}"
            );
        }
    }

    #[test]
    fn named_meeting_room_grounds() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
        let rules =
            crate::rules::Rules::load(format!("{root}/rules/default.ron").as_ref()).unwrap();
        let raw = campus(1000, 5, 1);
        let (id, name) = raw
            .areas
            .iter()
            .find_map(|a| {
                a.name
                    .clone()
                    .filter(|_| a.category == "room")
                    .map(|n| (a.id.clone(), n))
            })
            .unwrap();
        let alias = raw.areas.iter().find(|a| a.id == id).unwrap().aliases[0].clone();
        let map = Map::from_raw(raw, &rules.file.map).unwrap();
        let engine = crate::Engine::new(map, rules);
        assert_eq!(
            engine
                .ground(&format!("the {name} meeting room"))
                .unwrap()
                .goal
                .unwrap()
                .id,
            id
        );
        assert_eq!(
            engine
                .ground(&format!("go to room {alias}"))
                .unwrap()
                .goal
                .unwrap()
                .id,
            id
        );
    }
}
