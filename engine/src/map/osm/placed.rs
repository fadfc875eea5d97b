//! Placing what the OSM file lists on the map: indoor areas once per level they lie on, the
//! doors between them, exits and points of interest as small areas of their own.

use super::*;

/// The areas made so far and the doors between them, with what places nodes on them.
pub(super) struct Placed {
    pub(super) projector: Projector,
    pub(super) areas: Vec<RawArea>,
    /// Candidate -> its areas, one per level.
    pub(super) copies: Vec<Vec<usize>>,
    /// Indoor area -> the candidate it is a copy of (`copy_of` was a scan per pair: quadratic
    /// on maps whose level lists multiply the areas).
    pub(super) owner: Vec<usize>,
    /// How many areas come from candidates; exits and points of interest follow them.
    pub(super) indoor_count: usize,
    /// Node -> the candidates whose rings pass through it.
    pub(super) on_node: HashMap<i64, Vec<usize>>,
    pub(super) ids: Ids,
    pub(super) doors: Doors,
}

impl Placed {
    /// The indoor areas: each candidate's shape and description, once per level it lies on.
    pub(super) fn indoor(
        candidates: &[Candidate],
        polygons: &[Vec<LonLatPolygon>],
        projector: Projector,
        opts: &OsmOptions,
        warnings: &mut Vec<String>,
    ) -> Result<Placed, MapError> {
        let mut ids = Ids::default();
        let mut areas: Vec<RawArea> = Vec::with_capacity(candidates.len());
        let mut copies: Vec<Vec<usize>> = Vec::with_capacity(candidates.len());
        for (c, polys) in candidates.iter().zip(polygons) {
            let shape = build_shape(polys, &projector, &c.element)?;
            let fallback = area_kind(c.tags, &opts.tags).unwrap_or("area");
            let mut area = describe(c.tags, fallback, opts);
            area.polygon = shape.polygon;
            area.holes = shape.holes;
            area.parts = shape.parts;
            let base = id_base(c.tags, area.name.as_ref(), &c.fallback_id);
            let mut notes = Vec::new();
            let levels = osm_tags::levels_noted(c.tags, &mut notes);
            warnings.extend(notes.into_iter().map(|n| format!("{}: {n}", c.element)));
            let mut mine = Vec::new();
            for (id, level) in ids.per_level(&base, &c.fallback_id, levels) {
                let mut one = area.clone();
                (one.id, one.level) = (id, level);
                // A `ref` that became the id needs no alias; under `ref@level` it does.
                one.aliases.retain(|a| a != &one.id);
                mine.push(areas.len());
                areas.push(one);
            }
            copies.push(mine);
        }
        let indoor_count = areas.len();
        let mut owner = vec![usize::MAX; indoor_count];
        for (c, list) in copies.iter().enumerate() {
            for &i in list {
                owner[i] = c;
            }
        }
        let mut on_node: HashMap<i64, Vec<usize>> = HashMap::new();
        for (i, c) in candidates.iter().enumerate() {
            for &node in c.outers.iter().chain(&c.inners).flat_map(|r| r.iter()) {
                let list = on_node.entry(node).or_default();
                if !list.contains(&i) {
                    list.push(i);
                }
            }
        }
        Ok(Placed {
            projector,
            areas,
            copies,
            owner,
            indoor_count,
            on_node,
            ids,
            doors: Doors::default(),
        })
    }

    /// The areas (all levels) whose outlines pass through a node, on the node's levels if it says.
    pub(super) fn areas_on(&self, node: i64, levels: &[String]) -> Vec<usize> {
        let on = self.on_node.get(&node).map_or(&[][..], Vec::as_slice);
        let all = on.iter().flat_map(|&c| self.copies[c].iter().copied());
        all.filter(|&i| on_levels(&self.areas[i], levels)).collect()
    }

    /// Doors from `door=*` and `entrance=*` nodes two areas' outlines share; returns those
    /// nodes, sorted.
    pub(super) fn node_doors(
        &mut self,
        node_tags: &HashMap<i64, Tags>,
        warnings: &mut Vec<String>,
    ) -> Vec<i64> {
        let mut lone = 0;
        let mut door_nodes: Vec<i64> = node_tags
            .iter()
            .filter(|(_, t)| {
                ["door", "entrance"]
                    .iter()
                    .any(|k| t.get(*k).is_some_and(|v| v != "no"))
            })
            .map(|(id, _)| *id)
            .collect();
        door_nodes.sort_unstable();
        let areas = &self.areas;
        for &node in &door_nodes {
            let on = self.areas_on(node, &osm_tags::levels(&node_tags[&node]));
            let mut paired = false;
            for (k, &a) in on.iter().enumerate() {
                for &b in &on[k + 1..] {
                    // A node reused by outlines on two levels is not a door between them.
                    if areas[a].level == areas[b].level && self.owner[a] != self.owner[b] {
                        paired = true;
                        self.doors.add(&areas[a].id, &areas[b].id);
                    }
                }
            }
            if !paired && !is_landmark(&node_tags[&node]) {
                lone += 1;
            }
        }
        if lone > 0 {
            warnings.push(format!(
                "{lone} door node(s) are not shared by two indoor areas and were skipped"
            ));
        }
        door_nodes
    }

    /// Named, main and emergency entrances become small exit areas joined to the areas they
    /// open into.
    pub(super) fn entrances(
        &mut self,
        door_nodes: &[i64],
        file: &Elements,
        opts: &OsmOptions,
        warnings: &mut Vec<String>,
    ) {
        let (coords, node_tags) = (&file.coords, &file.node_tags);
        let entrances = door_nodes
            .iter()
            .filter(|n| is_landmark(&node_tags[n]) && coords.contains_key(n));
        let mut unplaced = 0;
        for &node in entrances {
            let tags = &node_tags[&node];
            let at = coords[&node];
            let at = self.projector.project(at.0, at.1);
            let mut levels = osm_tags::levels(tags);
            let on = self.areas_on(node, &levels);
            let areas = &self.areas;
            // Into the areas it is drawn on, or else the areas it stands in.
            let into: Vec<usize> = if on.is_empty() {
                (0..self.indoor_count)
                    .filter(|&i| on_levels(&areas[i], &levels) && inside(&areas[i], at))
                    .collect()
            } else {
                on
            };
            if levels.is_empty() {
                for l in into.iter().filter_map(|&i| areas[i].level.clone()) {
                    if !levels.contains(&l) {
                        levels.push(l);
                    }
                }
            }
            if levels.is_empty() && areas.iter().any(|a| a.level.is_some()) {
                unplaced += 1;
                continue;
            }
            let exit = exit_square(tags, opts, at, into.first().map(|&i| &areas[i]));
            let fallback = format!("entrance n{node}");
            // An empty `name` tag is no name: the node id names the exit instead.
            let base = exit
                .name
                .clone()
                .filter(|n| !n.trim().is_empty())
                .unwrap_or_else(|| fallback.clone());
            for (id, level) in self.ids.per_level(&base, &fallback, levels) {
                let mut one = exit.clone();
                (one.id, one.level) = (id, level);
                for &i in into.iter().filter(|&&i| self.areas[i].level == one.level) {
                    self.doors.add(&one.id, &self.areas[i].id);
                }
                self.areas.push(one);
            }
        }
        if unplaced > 0 {
            warnings.push(format!(
                "{unplaced} entrance node(s) have no `level` and are on no indoor area: skipped"
            ));
        }
    }

    /// Points of interest drawn as nodes (an ATM, a vending machine, a kiosk) inside an indoor
    /// area become small areas at their point with a door into it, as IMDF amenities do.
    pub(super) fn points_of_interest(
        &mut self,
        file: &Elements,
        opts: &OsmOptions,
        warnings: &mut Vec<String>,
        skipped: &mut Skipped,
    ) {
        let mut pois: Vec<i64> = file
            .node_tags
            .iter()
            .filter(|(_, t)| !t.contains_key("door") && !t.contains_key("entrance"))
            .filter(|(_, t)| place_tag(t).is_some())
            .map(|(id, _)| *id)
            .collect();
        pois.sort_unstable();
        for node in pois {
            let tags = &file.node_tags[&node];
            let tag = place_tag(tags).unwrap_or_default();
            if !known_place(tags, &opts.tags) {
                skipped.add("node(s)", tag, "no kind for that tag in the tag table");
                continue;
            }
            let Some(&(lon, lat)) = file.coords.get(&node) else {
                continue;
            };
            let at = self.projector.project(lon, lat);
            let mut notes = Vec::new();
            let mut levels = osm_tags::levels_noted(tags, &mut notes);
            warnings.extend(notes.into_iter().map(|n| format!("node {node}: {n}")));
            let areas = &self.areas;
            // The smallest indoor area it stands in, on its level when it gives one.
            let into = (0..self.indoor_count)
                .filter(|&i| on_levels(&areas[i], &levels) && inside(&areas[i], at))
                .min_by(|&a, &b| ring_size(&areas[a]).total_cmp(&ring_size(&areas[b])));
            let Some(into) = into else {
                skipped.add("node(s)", tag, "not inside any indoor area (on its level)");
                continue;
            };
            if levels.is_empty() {
                levels.extend(areas[into].level.clone());
            }
            let mut poi = describe(tags, "area", opts);
            poi.polygon = poi_square(&areas[into], at);
            let fallback = format!("n{node}");
            let base = id_base(tags, poi.name.as_ref(), &fallback);
            let container: Vec<usize> = self.copies[self.owner[into]].clone();
            for (id, level) in self.ids.per_level(&base, &fallback, levels) {
                let mut one = poi.clone();
                (one.id, one.level) = (id, level);
                one.aliases.retain(|a| a != &one.id);
                for &i in container
                    .iter()
                    .filter(|&&i| self.areas[i].level == one.level)
                {
                    self.doors.add(&one.id, &self.areas[i].id);
                }
                self.areas.push(one);
            }
        }
    }
}

/// The exit area of an entrance node at `at` (map metres), opening into `into` if it is on one.
fn exit_square(tags: &Tags, opts: &OsmOptions, at: Pt, into: Option<&RawArea>) -> RawArea {
    let mut exit = describe(&entrance_tags(tags), "exit", opts);
    exit.category = "exit".into();
    let h = ENTRANCE_SIZE_M / 2.0;
    // A node on an outline gets its square just outside the area it opens into, along the
    // outward normal of the nearest edge, so the exit does not overlap it (the door joins
    // them); a node inside an area stays put.
    let (x, y) = match into.and_then(|a| outward_normal(a, at)) {
        Some((nx, ny)) => {
            let push = h * std::f64::consts::SQRT_2 * 1.05;
            (at.0 + nx * push, at.1 + ny * push)
        }
        None => at,
    };
    exit.polygon = vec![
        (x - h, y - h),
        (x + h, y - h),
        (x + h, y + h),
        (x - h, y + h),
    ];
    exit
}

/// The square of a point of interest at `at` inside `into`.
fn poi_square(into: &RawArea, at: Pt) -> Vec<Pt> {
    // A machine against a wall: its square shrinks until it lies inside the area it stands
    // in, rather than poke into the shop next door.
    let square = |h: f64| {
        vec![
            (at.0 - h, at.1 - h),
            (at.0 + h, at.1 - h),
            (at.0 + h, at.1 + h),
            (at.0 - h, at.1 + h),
        ]
    };
    let mut h = POI_SIZE_M / 2.0;
    while h > 0.1 && !square(h).iter().all(|&p| inside(into, p)) {
        h /= 2.0;
    }
    square(h)
}
