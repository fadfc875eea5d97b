//! "opens onto", "backs onto", "faces" on the shipped maps: shared doors, shared walls without
//! one, and what lies across the corridor a door opens onto.

use beliefnav_engine::map::{load_raw_level, parse_ron, Map, RawMap};
use beliefnav_engine::result::{Grounding, Status, StepKind};
use beliefnav_engine::Engine;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn engine_of(raw: RawMap) -> Engine {
    let rules = crate::common::rules();
    let map = Map::from_raw(raw, &rules.file.map).expect("loads");
    Engine::new(map, rules)
}

fn office_raw() -> RawMap {
    let text = std::fs::read_to_string(format!("{ROOT}/maps/office.ron")).unwrap();
    parse_ron(&text, "office.ron").unwrap()
}

fn shipped(path: &str, level: Option<&str>) -> Engine {
    engine_of(load_raw_level(format!("{ROOT}/{path}").as_ref(), level).unwrap())
}

/// The step of kind `k` and its note.
fn step(g: &Grounding, k: StepKind) -> (&str, Vec<&str>) {
    let t = g
        .trace
        .iter()
        .find(|t| t.chain.kind == k)
        .unwrap_or_else(|| panic!("no {k:?} step in {:#?}", g.trace));
    let top = t.top.iter().map(|r| r.id.as_str()).collect();
    (t.note.as_deref().unwrap_or(""), top)
}

fn goal(g: &Grounding) -> &str {
    g.goal.as_ref().map_or("", |x| x.id.as_str())
}

#[test]
fn opens_onto_is_a_shared_door() {
    let e = engine_of(office_raw());
    // Of the eleven meeting rooms, yosemite (124, north of it) and 220 (south of it) have their
    // door on the corridor segment c-n-3.
    let g = e.ground("the meeting room that opens onto c-n-3").unwrap();
    let mut two: Vec<&str> = g.top.iter().take(2).map(|r| r.id.as_str()).collect();
    two.sort_unstable();
    assert_eq!(two, ["124", "220"], "{:?}", g.top);
    assert!(g.top[0].p + g.top[1].p > 0.98, "{:?}", g.top);
    let (note, _) = step(&g, StepKind::OpensOnto);
    let c = e.map.index_of("c-n-3").unwrap();
    let doors = e.map.doors.iter().filter(|d| d.a == c || d.b == c).count();
    assert!(
        note.contains(&format!(
            "the {doors} areas that share a door with corridor"
        )),
        "{note}"
    );
    // The kitchen shares a wall with the north entrance hall but its door is on c-n-3.
    let g = e
        .ground("the room that opens onto the north entrance hall")
        .unwrap();
    let (_, top) = step(&g, StepKind::OpensOnto);
    assert!(!top.contains(&"kitchen"), "{top:?}");
}

#[test]
fn written_after_its_landmark_in_a_clause() {
    // spine-hard HA-010: the lobby is what the main entrance opens into.
    let e = shipped("maps/spine.geojson", None);
    let phrase = "meet me in the large space on the south side of the hallway that the main entrance opens into";
    let g = e.ground(phrase).unwrap();
    assert_eq!(g.top[0].id, "LB", "{:#?}", g.trace);
    let (note, top) = step(&g, StepKind::OpensOnto);
    assert_eq!(top, ["LB"], "{note}");
}

#[test]
fn backs_onto_is_a_shared_wall_without_a_door() {
    let e = engine_of(office_raw());
    // The women's room shares its east wall with the kitchen; both open onto the corridor.
    let g = e.ground("the room that backs onto the kitchen").unwrap();
    assert_eq!((g.status, goal(&g)), (Status::Ok, "wc-w"), "{g:#?}");
    let (note, top) = step(&g, StepKind::BacksOnto);
    assert!(note.contains("but no door"), "{note}");
    // The corridor it has a door onto does not back onto it.
    assert!(!top.contains(&"c-n-3"), "{top:?}");
    // On the spine office the kitchen (208) lies between the women's room and a meeting room.
    let e = shipped("maps/spine.geojson", None);
    let g = e.ground("the room that backs onto the kitchen").unwrap();
    let mut two: Vec<&str> = g.top.iter().take(2).map(|r| r.id.as_str()).collect();
    two.sort_unstable();
    assert_eq!(two, ["207", "209"], "{:?}", g.top);
}

#[test]
fn backs_onto_needs_doors_the_map_lists() {
    let mut raw = office_raw();
    raw.doors.clear();
    let e = engine_of(raw);
    let g = e.ground("the room that backs onto the kitchen").unwrap();
    assert_ne!(g.status, Status::Ok, "{g:#?}");
    assert!(
        g.ignored
            .iter()
            .any(|i| i.reason.contains("lists no doors")),
        "{:#?}",
        g.ignored
    );
    // Opening onto it still reads shared walls as doors, and says so.
    let g = e.ground("the room that opens onto the kitchen").unwrap();
    let (note, _) = step(&g, StepKind::OpensOnto);
    assert!(note.contains("every shared wall stands for one"), "{note}");
}

#[test]
fn faces_is_across_the_corridor_its_door_opens_onto() {
    let e = engine_of(office_raw());
    // Kitchen (31-38, 40-50) opens onto c-n-3; across it, the south row's 220 is the meeting
    // room whose door is on c-n-3 too.
    let g = e.ground("the meeting room facing the kitchen").unwrap();
    assert_eq!((g.status, goal(&g)), (Status::Ok, "220"), "{g:#?}");
    let (note, _) = step(&g, StepKind::Faces);
    assert!(note.contains("across from kitchen"), "{note}");
    // What faces a corridor is what opens onto it.
    let e = shipped("maps/spine.geojson", None);
    let g = e.ground("the lab facing the main hallway").unwrap();
    let (note, top) = step(&g, StepKind::Faces);
    assert!(note.contains("opens onto hallway main hallway"), "{note}");
    assert!(!top.contains(&"H1"), "{top:?}");
    let g = e.ground("the room facing the kitchen").unwrap();
    assert_eq!(goal(&g), "111", "{:#?}", g.trace);
}

#[test]
fn on_a_real_imdf_level() {
    let e = shipped("maps/polymap-imdf", Some("Academic building №3:1"));
    let label = |g: &Grounding| g.top[0].label.clone();
    let g = e.ground("the bathroom that backs onto 111").unwrap();
    assert!(label(&g).contains("Restroom male"), "{:?}", g.top);
    let g = e.ground("the classroom facing 111").unwrap();
    assert!(label(&g).contains("Classroom 110"), "{:?}", g.top);
    let (note, _) = step(&g, StepKind::Faces);
    assert!(
        note.contains("across from auditorium Classroom 111"),
        "{note}"
    );
}
