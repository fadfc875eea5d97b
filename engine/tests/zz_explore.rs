use beliefnav_engine::{Engine, map::Map, rules::Rules, result::Status};
#[test]
#[ignore]
fn explore() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let rules = Rules::load(format!("{root}/rules/default.ron").as_ref()).unwrap();
    let map = Map::load(format!("{root}/maps/office.ron").as_ref(), &rules.file.map).unwrap();
    let e = Engine::new(map, rules);
    let heads = ["phone room", "meeting room", "office", "printer", "storage room", "working area"];
    let lms = ["kitchen","lobby","library","north exit","south exit","west exit","east exit","hardware lab","golden gate","yosemite","zion","redwood","game room","server room","men's room","denali","olympic","glacier"];
    let rels = ["near", "north of", "south of", "east of", "west of"];
    let top = |p: &str| { let g = e.ground(p).unwrap(); (g.goal.map(|g| g.id).unwrap_or_default(), g.status) };
    for h in heads {
        let mut cs = vec![];
        for r in rels { for l in lms { let c = format!("{r} the {l}"); let (t, _) = top(&format!("the {h} {c}")); cs.push((c, t)); } }
        for i in 0..cs.len() { for j in i+1..cs.len() {
            if cs[i].1 == cs[j].1 { continue; }
            let p = format!("the {h} {} and {}", cs[i].0, cs[j].0);
            let (t, s) = top(&p);
            if t != cs[i].1 && t != cs[j].1 && s == Status::Ok { println!("{p} -> {t}   ({} / {})", cs[i].1, cs[j].1); }
        }}
    }
}
