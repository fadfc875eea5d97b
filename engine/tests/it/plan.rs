//! Area-level planning over the door graph: shortest path, the paper's DFS, unreachable goals,
//! waypoints, and a plan on the office from the lobby to the grounding of "room 124".

use beliefnav_engine::map::{Map, RawArea, RawMap};
use beliefnav_engine::plan::{DoorGraph, Planner};
use beliefnav_engine::result::Plan;
use beliefnav_engine::rules::MapParams;
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn rect(id: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> RawArea {
    RawArea::new(id, "room", vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
}

/// `s` and `g` are joined two ways: through `z-short` (10 m straight) and through `l-long`, a
/// room 20 m away. DFS visits neighbours in id order, so it tries `l-long` first. `island` has
/// no door at all.
fn two_routes() -> Map {
    let raw = RawMap {
        robot_frame: None,
        name: "two routes".into(),
        north: 90.0,
        georef: None,
        start: Some("s".into()),
        areas: vec![
            rect("s", 0.0, 0.0, 2.0, 2.0),
            rect("z-short", 2.0, 0.0, 10.0, 2.0),
            rect("g", 10.0, 0.0, 12.0, 2.0),
            rect("l-long", 0.0, 20.0, 12.0, 22.0),
            rect("island", 30.0, 30.0, 32.0, 32.0),
        ],
        doors: [
            ("s", "z-short"),
            ("z-short", "g"),
            ("s", "l-long"),
            ("l-long", "g"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect(),
    };
    Map::from_raw(raw, &MapParams::default()).expect("two-routes map loads")
}

fn plan(m: &Map, from: &str, to: &str, planner: Planner) -> Option<Plan> {
    let g = DoorGraph::new(m);
    g.plan(
        m,
        m.index_of(from).unwrap(),
        m.index_of(to).unwrap(),
        planner,
    )
}

fn round(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn goal_of(m: &Map, id: &str) -> [f64; 2] {
    let a = &m.areas[m.index_of(id).unwrap()];
    [round(a.goal.x), round(a.goal.y)]
}

/// Every consecutive pair of the plan is a door of the map.
fn assert_connected(m: &Map, p: &Plan) {
    for w in p.areas.windows(2) {
        let (a, b) = (m.index_of(&w[0]).unwrap(), m.index_of(&w[1]).unwrap());
        assert!(
            m.doors
                .iter()
                .any(|d| (d.a, d.b) == (a, b) || (d.a, d.b) == (b, a)),
            "no door between {} and {}",
            w[0],
            w[1]
        );
    }
}

fn walked(p: &Plan) -> f64 {
    p.waypoints
        .windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

#[test]
fn shortest_picks_the_shorter_route() {
    let m = two_routes();
    let p = plan(&m, "s", "g", Planner::Shortest).expect("a path");
    assert_eq!(p.areas, ["s", "z-short", "g"]);
    assert_eq!(p.planner, "shortest");
    assert_eq!(p.from, "s");
    // Centre (1,1) -> door (2,1) -> centre (6,1) -> door (10,1) -> centre (11,1).
    assert!((p.length - 10.0).abs() < 0.05, "length {}", p.length);
    assert_connected(&m, &p);
}

#[test]
fn dfs_finds_a_path() {
    let m = two_routes();
    let p = plan(&m, "s", "g", Planner::Dfs).expect("a path");
    assert_eq!(p.planner, "dfs");
    assert_eq!(p.areas.first().map(String::as_str), Some("s"));
    assert_eq!(p.areas.last().map(String::as_str), Some("g"));
    assert_connected(&m, &p);
    // Neighbours in id order: `l-long` comes before `z-short`.
    assert_eq!(p.areas, ["s", "l-long", "g"]);
    let short = plan(&m, "s", "g", Planner::Shortest).unwrap();
    assert!(
        p.length > short.length,
        "dfs {} vs shortest {}",
        p.length,
        short.length
    );
}

#[test]
fn unreachable_goal_has_no_plan() {
    let m = two_routes();
    for planner in [Planner::Shortest, Planner::Dfs] {
        assert!(plan(&m, "s", "island", planner).is_none(), "{planner:?}");
        assert!(plan(&m, "island", "g", planner).is_none(), "{planner:?}");
    }
}

#[test]
fn waypoints_run_from_start_goal_point_to_goal_goal_point() {
    let m = two_routes();
    for planner in [Planner::Shortest, Planner::Dfs] {
        let p = plan(&m, "s", "g", planner).unwrap();
        assert_eq!(p.waypoints.first(), Some(&goal_of(&m, "s")), "{planner:?}");
        assert_eq!(p.waypoints.last(), Some(&goal_of(&m, "g")), "{planner:?}");
        // start, one door per step, goal
        assert_eq!(
            p.waypoints.len(),
            p.areas.len() + 1,
            "{planner:?}: {:?}",
            p.waypoints
        );
        assert!(
            (walked(&p) - p.length).abs() < 0.05,
            "{planner:?}: length {} vs walked {}",
            p.length,
            walked(&p)
        );
    }
}

#[test]
fn plan_to_the_start_itself_is_one_area() {
    let m = two_routes();
    let p = plan(&m, "g", "g", Planner::Shortest).expect("already there");
    assert_eq!(p.areas, ["g"]);
    assert_eq!(p.waypoints, vec![goal_of(&m, "g")]);
    assert_eq!(p.length, 0.0);
}

#[test]
fn inferred_doors_are_planned_through() {
    // No doors listed: adjacency from shared walls. a | b | c in a row.
    let raw = RawMap {
        robot_frame: None,
        name: "row".into(),
        north: 90.0,
        georef: None,
        start: None,
        areas: vec![
            rect("a", 0.0, 0.0, 4.0, 4.0),
            rect("b", 4.0, 0.0, 8.0, 4.0),
            rect("c", 8.0, 0.0, 12.0, 4.0),
        ],
        doors: vec![],
    };
    let m = Map::from_raw(raw, &MapParams::default()).unwrap();
    let p = plan(&m, "a", "c", Planner::Shortest).unwrap();
    assert_eq!(p.areas, ["a", "b", "c"]);
    assert!(
        p.waypoints.contains(&[4.0, 2.0]) && p.waypoints.contains(&[8.0, 2.0]),
        "doors at the wall middles: {:?}",
        p.waypoints
    );
}

fn office() -> Engine {
    let rules = crate::common::rules();
    let map = Map::load(format!("{ROOT}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    Engine::new(map, rules)
}

#[test]
fn office_plan_from_lobby_to_room_124() {
    let e = office();
    let g = e.ground("room 124").unwrap();
    for planner in [Planner::Shortest, Planner::Dfs] {
        let p = e
            .plan(&g, Some("lobby"), planner)
            .unwrap()
            .expect("124 is reachable from the lobby");
        assert_eq!(
            p.areas.first().map(String::as_str),
            Some("lobby"),
            "{planner:?}"
        );
        assert_eq!(
            p.areas.last().map(String::as_str),
            Some("124"),
            "{planner:?}"
        );
        assert_connected(&e.map, &p);
        assert_eq!(p.waypoints.first(), Some(&goal_of(&e.map, "lobby")));
        assert_eq!(
            p.waypoints.last().copied(),
            Some(g.goal.as_ref().unwrap().point),
            "{planner:?}"
        );
        let mut seen = p.areas.clone();
        seen.sort();
        seen.dedup();
        assert_eq!(
            seen.len(),
            p.areas.len(),
            "{planner:?} visits an area twice: {:?}",
            p.areas
        );
    }
    // Without `from`, the map's start (the lobby) is used.
    let p = e.plan(&g, None, Planner::Shortest).unwrap().unwrap();
    assert_eq!(p.from, "lobby");
    // 124 opens on the north corridor: the shortest path ends through it.
    let n = p.areas.len();
    assert_eq!(p.areas[n - 2], "c-n-3", "{:?}", p.areas);
    let dfs = e.plan(&g, None, Planner::Dfs).unwrap().unwrap();
    assert!(
        p.length <= dfs.length + 1e-9,
        "shortest {} > dfs {}",
        p.length,
        dfs.length
    );
}

#[test]
fn office_plan_from_unknown_area_suggests_an_id() {
    let e = office();
    let g = e.ground("room 124").unwrap();
    let err = e
        .plan(&g, Some("loby"), Planner::Shortest)
        .expect_err("`loby` is not an area");
    let shown = format!("{err} {err:?}");
    assert!(shown.contains("loby") && shown.contains("lobby"), "{shown}");
}

#[test]
fn no_goal_means_no_plan() {
    let e = office();
    let g = e.ground("the flux capacitor").unwrap();
    assert!(e
        .plan(&g, Some("lobby"), Planner::Shortest)
        .unwrap()
        .is_none());
}

/// The shortest walk from `from`'s goal point to `to`'s, by a plain Dijkstra over doors written
/// here (independent of `plan.rs`): a door reaches every door of the two areas it joins, at the
/// straight distance plus that door's cost; the walk starts at the doors of `from` and ends
/// from a door of `to`. Infinite when no door path joins them.
fn dijkstra_doors(m: &Map, from: usize, to: usize) -> f64 {
    if from == to {
        return 0.0;
    }
    let mut of: Vec<Vec<usize>> = vec![Vec::new(); m.len()];
    for (k, d) in m.doors.iter().enumerate() {
        of[d.a].push(k);
        of[d.b].push(k);
    }
    let n = m.doors.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    let start = m.areas[from].goal;
    for &k in &of[from] {
        dist[k] = dist[k].min((m.doors[k].point - start).norm() + m.doors[k].cost);
    }
    // O(n^2) selection: slow but obviously right, which is the point of a reference.
    let mut best = f64::INFINITY;
    while let Some(k) = (0..n)
        .filter(|&k| !done[k] && dist[k].is_finite())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[k] = true;
        let d = &m.doors[k];
        if d.a == to || d.b == to {
            best = best.min(dist[k] + (m.areas[to].goal - d.point).norm());
        }
        for area in [d.a, d.b] {
            for &j in &of[area] {
                let nd = dist[k] + (m.doors[j].point - d.point).norm() + m.doors[j].cost;
                if nd < dist[j] {
                    dist[j] = nd;
                }
            }
        }
    }
    best
}

/// The length a plan walks plus the cost of each door it passes (found by its waypoint).
fn walked_with_costs(m: &Map, p: &Plan) -> f64 {
    let mut cost = 0.0;
    for (k, w) in p.areas.windows(2).enumerate() {
        let (a, b) = (m.index_of(&w[0]).unwrap(), m.index_of(&w[1]).unwrap());
        let at = p.waypoints[k + 1];
        let door = m
            .doors
            .iter()
            .filter(|d| (d.a, d.b) == (a, b) || (d.a, d.b) == (b, a))
            .min_by(|x, y| {
                let dx = (x.point.x - at[0]).hypot(x.point.y - at[1]);
                let dy = (y.point.x - at[0]).hypot(y.point.y - at[1]);
                dx.total_cmp(&dy)
            })
            .expect("consecutive plan areas share a door");
        cost += door.cost;
    }
    p.length + cost
}

/// Every shipped map: the `shortest` plan is as short as an independent search says, for a
/// spread of start and goal areas (and no plan exactly where the search finds no path).
#[test]
fn shortest_plans_are_shortest_on_every_shipped_map() {
    let rules = crate::common::rules();
    let maps = [
        "office.ron",
        "spine.geojson",
        "berlin-hbf.osm",
        "tud-apb.osm",
        "polymap-imdf",
    ];
    for name in maps {
        let m = Map::load(format!("{ROOT}/maps/{name}").as_ref(), &rules.file.map)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = DoorGraph::new(&m);
        let n = m.len();
        let (mut planned, mut unreachable) = (0, 0);
        for from in (0..n).step_by((n / 6).max(1)) {
            for to in (0..n).step_by((n / 40).max(1)) {
                let want = dijkstra_doors(&m, from, to);
                let got = g.plan(&m, from, to, Planner::Shortest);
                let (a, b) = (&m.areas[from].id, &m.areas[to].id);
                match got {
                    None => {
                        assert!(
                            want.is_infinite(),
                            "{name}: {a} -> {b}: no plan, but {want:.2} m"
                        );
                        unreachable += 1;
                    }
                    Some(p) => {
                        assert_connected(&m, &p);
                        let walked = walked_with_costs(&m, &p);
                        // Waypoints and lengths are rounded to centimetres.
                        let slack = 0.01 * (p.waypoints.len() as f64 + 1.0);
                        assert!(
                            (walked - want).abs() <= slack,
                            "{name}: {a} -> {b}: plan walks {walked:.2} m, the shortest is {want:.2} m"
                        );
                        planned += 1;
                    }
                }
            }
        }
        assert!(
            planned > 20,
            "{name}: only {planned} plans ({unreachable} unreachable)"
        );
    }
}

/// The case the issue found: lobby -> kitchen was planned at 66.5 m (fewest detours through
/// area centres) while a 59.6 m walk exists.
#[test]
fn office_lobby_to_kitchen_takes_the_short_walk() {
    let e = office();
    let (from, to) = (
        e.map.index_of("lobby").unwrap(),
        e.map.index_of("kitchen").unwrap(),
    );
    let p = e.plan_between(from, to, Planner::Shortest).unwrap();
    assert!(p.length < 60.0, "{} m: {:?}", p.length, p.areas);
    assert_eq!(p.length, round(walked(&p)));
}
