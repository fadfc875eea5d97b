//! Maps: named polygon areas with derived geometry, a spatial index, adjacency and doors.
//!
//! Every format is read into a [`RawMap`] first; [`Map::from_raw`] validates it and derives all
//! geometry once (centroids, sizes, interior goal points, shared walls, the BVH), so queries
//! never recompute it and every format behaves the same afterwards.

pub mod error;
pub mod frame;
pub mod geojson;
pub mod geometry;
pub mod imdf;
mod imdf_places;
pub mod osm;
pub mod osm_tags;
pub(crate) mod outline;
pub mod outline_shape;
pub mod parts;
pub mod project;
pub mod raw;
pub(crate) mod validate;
pub mod wings;

use std::collections::HashMap;
use std::path::Path;

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};

pub use error::MapError;
use geometry::{Shape, P2};
pub use raw::{RawArea, RawMap};

use crate::rules::MapParams;

/// Distances this close are one distance: far above the rounding of coordinates in metres
/// (~1e-13 for a building), far below anything drawn. Comparisons against a cutoff allow it, so
/// a cutoff met exactly (round coordinates make that common) is met however the map is turned.
pub(crate) const TIE_METRES: f64 = 1e-9;

/// One area of the map with its derived geometry.
#[derive(Debug, Clone)]
pub struct Area {
    pub id: String,
    pub category: String,
    pub subcategory: Option<String>,
    pub name: Option<String>,
    pub aliases: Vec<String>,
    pub level: Option<String>,
    pub shapes: Vec<Shape>,
    pub centroid: P2,
    /// Surface in square metres.
    pub size: f64,
    pub lo: P2,
    pub hi: P2,
    /// A point inside the area, away from its walls: where the robot is sent.
    pub goal: P2,
}

impl Area {
    /// Whether its category or subcategory is one of `kinds` (case-insensitive).
    pub fn is_any_of(&self, kinds: &[String]) -> bool {
        kinds.iter().any(|c| {
            c.eq_ignore_ascii_case(&self.category)
                || self
                    .subcategory
                    .as_deref()
                    .is_some_and(|s| c.eq_ignore_ascii_case(s))
        })
    }

    /// "meeting room yosemite (124)": what a person would call it.
    pub fn label(&self) -> String {
        let kind = self.subcategory.as_deref().unwrap_or(&self.category);
        // Machine ids (IMDF uuids) say nothing to a person: leave them out of the label.
        let machine_id = self.id.len() > 16;
        match &self.name {
            Some(n) if !n.is_empty() && machine_id && !n.eq_ignore_ascii_case(kind) => {
                format!("{kind} {n}")
            }
            _ if machine_id => kind.to_string(),
            Some(n) if !n.is_empty() && !n.eq_ignore_ascii_case(kind) && n != &self.id => {
                format!("{kind} {n} ({})", self.id)
            }
            _ if kind.eq_ignore_ascii_case(&self.id) => kind.to_string(),
            _ => format!("{kind} {}", self.id),
        }
    }
}

/// A connection the planner may use.
#[derive(Debug, Clone)]
pub struct Door {
    pub a: usize,
    pub b: usize,
    /// Where to pass: the middle of the shared wall, or between the closest points.
    pub point: P2,
    /// Extra metres for using it (changing level); 0 for a plain door.
    pub cost: f64,
}

/// For each area, the areas sharing a wall with it: `(other, shared length, wall midpoint)`.
pub type Touching = Vec<Vec<(usize, f64, P2)>>;

/// A validated map.
pub struct Map {
    pub name: String,
    /// Unit vector of north in map coordinates.
    pub north: nalgebra::Vector2<f64>,
    pub start: Option<usize>,
    pub areas: Vec<Area>,
    pub doors: Vec<Door>,
    /// The WGS84 projection of the map's metres, when the map is georeferenced.
    pub georef: Option<project::Projector>,
    /// Map metres to the robot's own map frame, when the map file gives one.
    pub robot_frame: Option<frame::Transform>,
    /// True when `doors` were inferred from shared walls because the map listed none.
    pub doors_inferred: bool,
    /// Areas sharing a wall: `(other, shared length, wall midpoint)`.
    pub touching: Vec<Vec<(usize, f64, P2)>>,
    /// The plan's separate parts (buildings drawn apart: [`parts::Parts`]).
    pub parts: parts::Parts,
    /// The straight arms of its buildings, computed on first use ([`Map::wings`]).
    wings: std::sync::OnceLock<wings::Wings>,
    pub lo: P2,
    pub hi: P2,
    by_id: HashMap<String, usize>,
    bvh: Bvh,
}

impl Map {
    /// Reads a map by extension: `.ron`, `.geojson`/`.json`, `.osm`, or an IMDF folder.
    pub fn load(path: &Path, params: &MapParams) -> Result<Map, MapError> {
        Map::load_level(path, None, params)
    }

    /// Like [`Map::load`]; `level` selects one level of an IMDF venue ("BUILDING:LEVEL").
    pub fn load_level(
        path: &Path,
        level: Option<&str>,
        params: &MapParams,
    ) -> Result<Map, MapError> {
        Map::load_with(
            path,
            &LoadOptions {
                level,
                ..LoadOptions::default()
            },
            params,
        )
    }

    /// Like [`Map::load`] with format options (IMDF level and label language).
    pub fn load_with(path: &Path, opts: &LoadOptions, params: &MapParams) -> Result<Map, MapError> {
        check_size(path, params)?;
        Map::from_raw(load_raw_with(path, opts)?, params)
    }

    /// Validates a raw map and derives its geometry.
    pub fn from_raw(raw: RawMap, params: &MapParams) -> Result<Map, MapError> {
        if raw.areas.is_empty() {
            return Err(MapError::invalid(
                format!("map `{}` has no areas", raw.name),
                Some("add at least one area with an id, a category and a polygon".into()),
            ));
        }
        if !raw.north.is_finite() {
            return Err(MapError::invalid(
                "`north` is not a finite angle",
                Some("give north in degrees, e.g. 90.0 for +y".into()),
            ));
        }
        if raw.areas.len() > params.max_areas {
            return Err(MapError::invalid(
                format!(
                    "map `{}` has {} areas; at most {} are accepted",
                    raw.name,
                    raw.areas.len(),
                    params.max_areas
                ),
                Some("split the map by building or level (`--level`), or raise `map.max_areas` in the rule file".into()),
            ));
        }
        // -270 and 90 are the same north: normalise first so every later angle agrees.
        let rad = raw.north.rem_euclid(360.0).to_radians();
        let north = nalgebra::Vector2::new(rad.cos(), rad.sin());
        let mut by_id = HashMap::new();
        let mut areas = Vec::with_capacity(raw.areas.len());
        for (i, a) in raw.areas.into_iter().enumerate() {
            check_text_lengths(i, &a)?;
            if a.id.trim().is_empty() {
                return Err(MapError::invalid(
                    format!("area #{i} has an empty id"),
                    Some("give every area a unique id".into()),
                ));
            }
            if by_id.insert(a.id.clone(), i).is_some() {
                return Err(MapError::invalid(
                    format!("duplicate area id `{}`", a.id),
                    Some("area ids must be unique; rename one of them".into()),
                ));
            }
            areas.push(build_area(a, params, &north)?);
        }
        let aabbs: Vec<Aabb> = areas.iter().map(|a| Aabb::new(a.lo, a.hi)).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        let (mut lo, mut hi) = (areas[0].lo, areas[0].hi);
        for a in &areas {
            lo = lo.inf(&a.lo);
            hi = hi.sup(&a.hi);
        }
        let start = match raw.start {
            Some(s) => Some(
                *by_id
                    .get(&s)
                    .ok_or_else(|| unknown_id(&s, &by_id, "start"))?,
            ),
            None => None,
        };
        let georef = match raw.georef {
            Some((lon, lat)) => Some(project::Projector::new(lon, lat)?),
            None => None,
        };
        let robot_frame = match raw.robot_frame {
            Some(t) => Some(t.checked("the map's `robot_frame`").map_err(|e| {
                MapError::invalid(
                    e.to_string(),
                    Some("fix `robot_frame` in the map file".into()),
                )
            })?),
            None => None,
        };
        let mut map = Map {
            robot_frame,
            name: raw.name,
            north,
            start,
            areas,
            doors: Vec::new(),
            georef,
            doors_inferred: raw.doors.is_empty(),
            touching: Vec::new(),
            parts: parts::Parts::default(),
            wings: std::sync::OnceLock::new(),
            lo,
            hi,
            by_id,
            bvh,
        };
        map.touching = map.compute_touching(params)?;
        map.parts = parts::Parts::of_map(&map);
        map.doors = if raw.doors.is_empty() {
            map.touching
                .iter()
                .enumerate()
                .flat_map(|(a, t)| {
                    t.iter()
                        .filter(move |(b, len, _)| *b > a && *len >= params.adjacency_min_shared)
                        .map(move |(b, _, p)| Door {
                            a,
                            b: *b,
                            point: *p,
                            cost: 0.0,
                        })
                })
                .collect()
        } else {
            let mut doors = Vec::new();
            for (x, y) in &raw.doors {
                let a = *map
                    .by_id
                    .get(x)
                    .ok_or_else(|| unknown_id(x, &map.by_id, "door"))?;
                let b = *map
                    .by_id
                    .get(y)
                    .ok_or_else(|| unknown_id(y, &map.by_id, "door"))?;
                if a == b {
                    return Err(MapError::invalid(
                        format!("door (`{x}`, `{y}`) connects an area to itself"),
                        Some("a door joins two different areas".into()),
                    ));
                }
                let point = map.touching[a]
                    .iter()
                    .find(|t| t.0 == b)
                    .map(|t| t.2)
                    .unwrap_or_else(|| {
                        let pa = map.closest_point(a, &map.areas[b].centroid);
                        let pb = map.closest_point(b, &map.areas[a].centroid);
                        P2::from((pa.coords + pb.coords) / 2.0)
                    });
                doors.push(Door {
                    a,
                    b,
                    point,
                    cost: 0.0,
                });
            }
            doors
        };
        map.link_levels(params);
        Ok(map)
    }

    /// Joins stairs and elevators of different levels whose footprints overlap, so plans can
    /// change floor; each such link costs `level_change_cost` extra metres.
    fn link_levels(&mut self, params: &MapParams) {
        let vertical = |a: &Area| a.is_any_of(&params.vertical_categories);
        let listed: std::collections::HashSet<(usize, usize)> = self
            .doors
            .iter()
            .map(|d| (d.a.min(d.b), d.a.max(d.b)))
            .collect();
        // A negative or NaN cost would make shortest paths loop; the rule check refuses them,
        // and this keeps a hand-built MapParams from doing harm.
        let cost = params.level_change_cost.max(0.0);
        // Each stair joins the level right above it (and so, from there, the one below): a
        // stairwell drawn on 6,000 levels is 6,000 links, not one per pair of its copies.
        let height = |a: &Area| -> f64 {
            a.level
                .as_deref()
                .into_iter()
                .flat_map(|l| l.split(';'))
                .filter_map(|l| level_short(l).parse::<f64>().ok())
                .fold(f64::INFINITY, f64::min)
        };
        // Heights once per area: a stairwell on 6,000 levels has 6,000 copies in every box query.
        let heights: Vec<f64> = self.areas.iter().map(height).collect();
        let mut links = Vec::new();
        for (i, a) in self.areas.iter().enumerate().filter(|(_, a)| vertical(a)) {
            let h = heights[i];
            let mut partners: Vec<(usize, f64)> = self
                .within_box(a.lo, a.hi, 0.0)
                .into_iter()
                .filter(|&j| j != i && a.level != self.areas[j].level && vertical(&self.areas[j]))
                .map(|j| (j, heights[j]))
                .collect();
            partners.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
            let overlaps = |j: usize| {
                let b = &self.areas[j];
                self.contains(i, &b.centroid) || self.contains(j, &a.centroid)
            };
            // Each pair once: numbered levels from the lower side to the next level up that
            // overlaps; labels on one height ("0;1" and "0") or without a number, every pair.
            let mut next = f64::INFINITY;
            for (j, hj) in partners {
                let keep = if h.is_finite() && hj.is_finite() {
                    if hj > next {
                        continue;
                    }
                    let up = hj > h;
                    (up || (hj == h && j > i)) && overlaps(j) && {
                        if up {
                            next = hj;
                        }
                        true
                    }
                } else {
                    j > i && overlaps(j)
                };
                if keep && !listed.contains(&(i.min(j), i.max(j))) {
                    links.push(Door {
                        a: i,
                        b: j,
                        point: a.goal,
                        cost,
                    });
                }
            }
        }
        self.doors.extend(links);
    }

    /// Pairs of areas sharing a wall, refused once there are more than [`max_wall_pairs`]:
    /// areas side by side on a floor share walls with a few neighbours each (a plan is a
    /// planar map), so only areas drawn on top of one another get there, and storing every
    /// pair of them (and a door per pair) grows with the square of their number.
    fn compute_touching(&self, params: &MapParams) -> Result<Touching, MapError> {
        let tol = params.adjacency_tolerance;
        let limit = max_wall_pairs(self.areas.len());
        let mut pairs = 0usize;
        let mut touching = vec![Vec::new(); self.areas.len()];
        for (i, a) in self.areas.iter().enumerate() {
            for j in self.within_box(a.lo, a.hi, tol) {
                if j <= i || !self.same_level(i, j) {
                    continue;
                }
                let (len, mid) = geometry::shared_wall(&a.shapes, &self.areas[j].shapes, tol);
                if let Some(mid) = mid.filter(|_| len > 0.0) {
                    touching[i].push((j, len, mid));
                    touching[j].push((i, len, mid));
                    pairs += 1;
                }
            }
            if pairs > limit {
                let busiest = (0..=i).max_by_key(|&k| touching[k].len()).unwrap_or(i);
                let n = touching[busiest].len();
                return Err(MapError::invalid(
                    format!(
                        "map `{}` has more than {limit} pairs of areas sharing a wall ({} areas): areas are drawn on top of one another (`{}` shares walls with {n} others)",
                        self.name,
                        self.areas.len(),
                        self.areas[busiest].id
                    ),
                    Some("remove the repeated areas (`beliefnav check` lists overlapping ones), or give each its own `level`".into()),
                ));
            }
        }
        Ok(touching)
    }

    /// The wings of the plan's buildings ([`wings::Wings`]), read from the floor's shape the
    /// first time a command names one.
    pub fn wings(&self) -> &wings::Wings {
        self.wings.get_or_init(|| wings::Wings::of_map(self))
    }

    pub fn len(&self) -> usize {
        self.areas.len()
    }

    pub fn is_empty(&self) -> bool {
        self.areas.is_empty()
    }

    pub fn index_of(&self, id: &str) -> Option<usize> {
        self.by_id.get(id).copied()
    }

    /// Like [`Map::index_of`] but with a "did you mean" error.
    pub fn require(&self, id: &str, what: &str) -> Result<usize, MapError> {
        self.index_of(id)
            .ok_or_else(|| unknown_id(id, &self.by_id, what))
    }

    /// Whether two areas share a level; an area on several levels (`"-1;0"`, a stair or a
    /// ramp as OSM tags them) shares each of them.
    pub fn same_level(&self, a: usize, b: usize) -> bool {
        same_level_labels(
            self.areas[a].level.as_deref(),
            self.areas[b].level.as_deref(),
        )
    }

    /// Areas whose bounding boxes meet the box `[lo, hi]` grown by `margin`.
    pub fn within_box(&self, lo: P2, hi: P2, margin: f64) -> Vec<usize> {
        let m = nalgebra::Vector2::new(margin, margin);
        let aabb = Aabb::new(lo - m, hi + m);
        self.bvh.intersect_aabb(&aabb).map(|i| i as usize).collect()
    }

    /// Areas on the same level as `i` whose boxes come within `radius` of its box: a superset of
    /// those within `radius` by polygon gap, which depends on how the map is turned. Callers cut
    /// by distance ([`Map::gap_within`]); the boxes only narrow the search.
    pub fn around(&self, i: usize, radius: f64) -> Vec<usize> {
        let a = &self.areas[i];
        let mut v: Vec<usize> = self
            .within_box(a.lo, a.hi, radius)
            .into_iter()
            .filter(|&j| self.same_level(i, j))
            .collect();
        v.sort_unstable();
        v
    }

    /// The long axis of area `i` (a unit vector) and its elongation `1 - l2/l1` (0 for a square
    /// or a disc, towards 1 for a corridor), from the second moments of its outline's vertices.
    pub fn principal_axis(&self, i: usize) -> (nalgebra::Vector2<f64>, f64) {
        let a = &self.areas[i];
        let pts: Vec<nalgebra::Vector2<f64>> = a
            .shapes
            .iter()
            .flat_map(|s| s.outer.iter())
            .map(|p| p - a.centroid)
            .collect();
        if pts.len() < 3 {
            return (nalgebra::Vector2::x(), 0.0);
        }
        let cov = pts
            .iter()
            .map(|p| p * p.transpose())
            .fold(nalgebra::Matrix2::zeros(), |m, x| m + x);
        let eig = cov.symmetric_eigen();
        let (big, small) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let l1 = eig.eigenvalues[big];
        let el = if l1 > 0.0 {
            (1.0 - eig.eigenvalues[small].max(0.0) / l1).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (eig.eigenvectors.column(big).into_owned(), el)
    }

    /// Gap between two areas in metres (0 when touching); infinite across levels.
    pub fn gap(&self, a: usize, b: usize) -> f64 {
        if !self.same_level(a, b) {
            return f64::INFINITY;
        }
        let (x, y) = (&self.areas[a], &self.areas[b]);
        // The polygon gap is never below the box gap; the max keeps rounding from saying less.
        geometry::gap(&x.shapes, &y.shapes).max(self.box_gap(a, b))
    }

    /// Distance between the bounding boxes of two areas (0 when they overlap).
    fn box_gap(&self, a: usize, b: usize) -> f64 {
        let (x, y) = (&self.areas[a], &self.areas[b]);
        let dx = (x.lo.x - y.hi.x).max(y.lo.x - x.hi.x).max(0.0);
        let dy = (x.lo.y - y.hi.y).max(y.lo.y - x.hi.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// The gap between two areas when it may be at most `limit`; `None` when their boxes are
    /// already farther apart (the cheap test spares the polygon distance).
    /// A gap of exactly `limit` (round coordinates make them common) is within it however the
    /// map is turned.
    pub fn gap_within(&self, a: usize, b: usize, limit: f64) -> Option<f64> {
        let limit = limit + TIE_METRES;
        if !self.same_level(a, b) || self.box_gap(a, b) > limit {
            return None;
        }
        let g = self.gap(a, b);
        (g <= limit).then_some(g)
    }

    /// The point of area `i` closest to `p`.
    pub fn closest_point(&self, i: usize, p: &P2) -> P2 {
        let mut best = (f64::INFINITY, *p);
        for s in &self.areas[i].shapes {
            let q = s.closest_point(p);
            let d = (q - p).norm();
            if d < best.0 {
                best = (d, q);
            }
        }
        best.1
    }

    /// The distance from `p` to area `i` (0 inside it) and the mean offset `p - q` over the
    /// points `q` of `i` at that distance. A point equidistant from two corners lies straight out
    /// from between them, not beside one of them: picking one would leave the choice to rounding,
    /// which changes when the map is turned.
    pub fn offset_from(&self, i: usize, p: &P2) -> (f64, nalgebra::Vector2<f64>) {
        let mut nearest: Vec<(f64, P2)> = Vec::new();
        for s in &self.areas[i].shapes {
            if s.contains(p) {
                return (0.0, nalgebra::Vector2::zeros());
            }
            nearest.extend(s.segments().map(|seg| {
                let q = parry2d_f64::query::PointQuery::project_local_point(&seg, p, true).point;
                ((q - p).norm(), q)
            }));
        }
        let best = nearest.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
        if !best.is_finite() {
            return (0.0, nalgebra::Vector2::zeros());
        }
        // Ties to a nanometre; a corner is the end of two edges: counted once.
        let mut tied: Vec<P2> = Vec::new();
        for (d, q) in nearest {
            if d <= best + TIE_METRES && tied.iter().all(|t| (t - q).norm() > TIE_METRES) {
                tied.push(q);
            }
        }
        let mean = tied
            .iter()
            .fold(nalgebra::Vector2::zeros(), |m, q| m + q.coords)
            / tied.len() as f64;
        (best, p.coords - mean)
    }

    /// Whether point `p` lies inside area `i`.
    pub fn contains(&self, i: usize, p: &P2) -> bool {
        self.areas[i].shapes.iter().any(|s| s.contains(p))
    }

    /// The unit normal of area `i`'s wall from `p` to `q` that leaves the area: one side of a
    /// wall is in it along all of the wall (tested at its middle, so a concave outline's wall is
    /// judged right, where the direction from the centre may point the other way). `None` for a
    /// wall of no length.
    pub(crate) fn outward_normal(&self, i: usize, p: P2, q: P2) -> Option<nalgebra::Vector2<f64>> {
        let len = (q - p).norm();
        if len < 1e-9 {
            return None;
        }
        let n = nalgebra::Vector2::new(-(q - p).y, (q - p).x) / len;
        let mid = P2::from((p.coords + q.coords) / 2.0);
        Some(if self.contains(i, &(mid + n * 1e-3)) {
            -n
        } else {
            n
        })
    }

    /// The point of area `area`'s door nearest `at`; `None` for an area with no door.
    pub fn nearest_door(&self, area: usize, at: &P2) -> Option<P2> {
        self.doors
            .iter()
            .filter(|d| d.a == area || d.b == area)
            .map(|d| d.point)
            .min_by(|a, b| (a - at).norm().total_cmp(&(b - at).norm()))
    }

    /// Areas (other than `i`) whose centroid lies inside area `i`: its rooms, if it is a wing.
    /// When none does and the outline is nearly convex, areas in its notches count (the convex
    /// hull): rooms cut out of a lounge are still "in" it.
    pub fn inside(&self, i: usize) -> Vec<usize> {
        let a = &self.areas[i];
        let smaller: Vec<usize> = self
            .within_box(a.lo, a.hi, 0.0)
            .into_iter()
            .filter(|&j| j != i && self.same_level(i, j) && self.areas[j].size < a.size)
            .collect();
        let within: Vec<usize> = smaller
            .iter()
            .copied()
            .filter(|&j| self.contains(i, &self.areas[j].centroid))
            .collect();
        if !within.is_empty() {
            return within;
        }
        let points: Vec<P2> = a
            .shapes
            .iter()
            .flat_map(|s| s.outer.iter().copied())
            .collect();
        let hull = parry2d_f64::transformation::convex_hull(&points);
        // Only for nearly convex outlines: the hull of an L-shaped corridor would swallow the
        // rooms along it.
        if hull.len() < 3 || a.size < 0.75 * geometry::signed_area(&hull).abs() {
            return Vec::new();
        }
        smaller
            .into_iter()
            .filter(|&j| parry2d_f64::utils::point_in_poly2d(&self.areas[j].centroid, &hull))
            .collect()
    }

    /// Projection of a point on the direction `angle` (degrees from east, relative to north).
    pub fn direction(&self, angle_deg: f64) -> nalgebra::Vector2<f64> {
        // Map angles are given with north at 90 degrees; rotate so the map's north is honoured.
        let north = self.north.y.atan2(self.north.x);
        let a = angle_deg.to_radians() - std::f64::consts::FRAC_PI_2 + north;
        nalgebra::Vector2::new(a.cos(), a.sin())
    }
}

/// Whether two level labels share a level (`"-1;0"` is on both); see [`Map::same_level`].
pub(crate) fn same_level_labels(a: Option<&str>, b: Option<&str>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) if x != y && (x.contains(';') || y.contains(';')) => x
            .split(';')
            .any(|l| y.split(';').any(|m| l.trim() == m.trim())),
        (x, y) => x == y,
    }
}

/// The most characters of an id, name, alias, category or level label. Names on real maps
/// are a few words; a megabyte "name" is a broken export, and every later step (index, trace,
/// messages) would copy it.
pub const MAX_NAME_CHARS: usize = 1_000;

/// At most this many pairs of areas may share a wall: a few per area on a real floor plan.
pub fn max_wall_pairs(areas: usize) -> usize {
    16 * areas + 1_000
}

fn check_text_lengths(i: usize, a: &RawArea) -> Result<(), MapError> {
    let fields = [
        ("id", Some(&a.id)),
        ("name", a.name.as_ref()),
        ("category", Some(&a.category)),
    ]
    .into_iter()
    .chain([
        ("subcategory", a.subcategory.as_ref()),
        ("level", a.level.as_ref()),
    ])
    .chain(a.aliases.iter().map(|x| ("alias", Some(x))));
    for (what, text) in fields {
        let Some(text) = text else { continue };
        if text.len() > MAX_NAME_CHARS && text.chars().count() > MAX_NAME_CHARS {
            let shown = crate::limits::clip(text, 40);
            return Err(MapError::invalid(
                format!(
                    "area #{i}: its {what} `{shown}` has {} characters; at most {MAX_NAME_CHARS} are accepted",
                    text.chars().count()
                ),
                Some(format!("shorten the {what}: names on a map are a few words")),
            ));
        }
    }
    Ok(())
}

fn unknown_id(id: &str, by_id: &HashMap<String, usize>, what: &str) -> MapError {
    let best = by_id
        .keys()
        .map(|k| (strsim::levenshtein(k, id), k))
        .min()
        .filter(|(d, _)| *d <= 3)
        .map(|(_, k)| k.clone());
    MapError::invalid(
        format!("{what} names unknown area `{id}`"),
        Some(match best {
            Some(b) => format!("did you mean `{b}`?"),
            None => "use an area id from the map".into(),
        }),
    )
}

fn build_area(
    a: RawArea,
    params: &MapParams,
    north: &nalgebra::Vector2<f64>,
) -> Result<Area, MapError> {
    let g = validate::area_geometry(&a, params.max_vertices, north)
        .map_err(|p| MapError::invalid(p.message, Some(p.help)))?;
    Ok(Area {
        id: a.id,
        category: a.category,
        subcategory: a.subcategory,
        name: a.name,
        aliases: a.aliases,
        level: a.level,
        shapes: g.shapes,
        centroid: g.centroid,
        size: g.size,
        lo: g.lo,
        hi: g.hi,
        goal: g.goal,
    })
}

/// The map's levels, lowest first: `(height, label)`, ordered by the number in the label (its
/// part after the last `:` for IMDF's "BUILDING:LEVEL"), labels without one after, by name. An
/// area labelled `"-1;0"` is on both levels.
pub fn levels(map: &Map) -> Vec<(f64, String)> {
    let mut out: Vec<(f64, String)> = map
        .areas
        .iter()
        .filter_map(|a| a.level.as_deref())
        .flat_map(|l| l.split(';').map(|x| x.trim().to_string()))
        .map(|l| {
            let h = level_short(&l)
                .trim()
                .parse::<f64>()
                .unwrap_or(f64::INFINITY);
            (h, l)
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    out.dedup_by(|a, b| a.1 == b.1);
    out
}

/// Whether an area's level label puts it on `level` (one of its `;`-separated labels).
pub fn on_level(area: &Area, level: &str) -> bool {
    area.level
        .as_deref()
        .is_some_and(|l| l.split(';').any(|x| x.trim() == level))
}

/// The level's own name: "1" for IMDF's "Academic building №3:1".
pub fn level_short(label: &str) -> &str {
    label.rsplit(':').next().unwrap_or(label).trim()
}

/// Refuses a map file (or an IMDF folder's files) larger than `map.max_file_bytes`, before
/// reading it, and anything that is neither a file nor a folder (a FIFO, `/dev/zero`).
pub fn check_size(path: &Path, params: &MapParams) -> Result<(), MapError> {
    let files: Vec<std::path::PathBuf> = if path.is_dir() {
        [
            "unit", "level", "opening", "building", "venue", "occupant", "anchor", "amenity",
        ]
        .iter()
        .map(|n| path.join(format!("{n}.geojson")))
        .filter(|p| p.exists())
        .collect()
    } else {
        vec![path.to_path_buf()]
    };
    for f in files {
        crate::limits::check_file(&f, params.max_file_bytes, "map", "`map.max_file_bytes`")
            .map_err(|e| MapError::invalid(e.message, e.help))?;
    }
    Ok(())
}

/// Reads any supported map file into its raw form.
pub fn load_raw(path: &Path) -> Result<RawMap, MapError> {
    load_raw_level(path, None)
}

/// Options that only some formats read.
#[derive(Debug, Clone, Copy, Default)]
pub struct LoadOptions<'a> {
    /// One level of an IMDF venue, "BUILDING NAME:LEVEL SHORT NAME".
    pub level: Option<&'a str>,
    /// Preferred language of IMDF labels and OSM names (default "en").
    pub language: Option<&'a str>,
    /// An OSM tag table to use instead of the built-in `rules/osm.ron`.
    pub osm_tags: Option<&'a Path>,
}

/// Reads any supported map, keeping only `level` when it is given.
pub fn load_raw_level(path: &Path, level: Option<&str>) -> Result<RawMap, MapError> {
    load_raw_with(
        path,
        &LoadOptions {
            level,
            ..LoadOptions::default()
        },
    )
}

/// Reads any supported map with format options.
pub fn load_raw_with(path: &Path, opts: &LoadOptions) -> Result<RawMap, MapError> {
    if path.is_dir() {
        let mut imdf_opts = imdf::ImdfOptions {
            level: opts.level.map(str::to_string),
            ..Default::default()
        };
        if let Some(lang) = opts.language {
            imdf_opts.language = lang.to_string();
        }
        return imdf::load_imdf(path, &imdf_opts);
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let raw = match ext.as_str() {
        "ron" => load_ron(path),
        "geojson" | "json" => geojson::load_geojson(path),
        "osm" => osm::load_osm_with(path, &osm_options(opts)?).map(|(map, _)| map),
        _ => Err(MapError::Format {
            path: path.display().to_string(),
        }),
    }?;
    match opts.level {
        Some(level) => keep_level(raw, level, path),
        None => Ok(raw),
    }
}

/// The OSM reading options that `opts` asks for: its tag table (or the built-in one) and language.
pub fn osm_options(opts: &LoadOptions) -> Result<osm::OsmOptions, MapError> {
    let mut out = osm::OsmOptions::default();
    if let Some(path) = opts.osm_tags {
        out.tags = osm_tags::OsmTags::from_path(path)?;
    }
    if let Some(lang) = opts.language {
        out.language = lang.to_string();
    }
    Ok(out)
}

/// The areas on one level of a map whose areas carry level labels (RON, GeoJSON, OSM), with the
/// doors between them. A label may list several levels (`"0;1"`, OSM's way of writing an area
/// that spans floors); the area is kept when any of them is `level`.
pub(crate) fn keep_level(mut raw: RawMap, level: &str, path: &Path) -> Result<RawMap, MapError> {
    let wanted = level.trim();
    let on_level = |a: &RawArea| {
        a.level
            .as_deref()
            .is_some_and(|l| l.split(';').any(|one| one.trim() == wanted))
    };
    if !raw.areas.iter().any(on_level) {
        let mut known: Vec<&str> = raw
            .areas
            .iter()
            .filter_map(|a| a.level.as_deref())
            .flat_map(|l| l.split(';').map(str::trim))
            .collect();
        known.sort_unstable();
        known.dedup();
        let help = if known.is_empty() {
            "this map has no level labels: leave out --level".to_string()
        } else {
            let guess = geojson::did_you_mean(wanted, known.iter().copied());
            let list = known.iter().map(|l| format!("`{l}`")).collect::<Vec<_>>();
            format!(
                "{}available levels: {}",
                guess.map_or(String::new(), |g| g + " "),
                list.join(", ")
            )
        };
        return Err(MapError::invalid(
            format!("unknown level `{level}` in map `{}`", path.display()),
            Some(help),
        ));
    }
    raw.areas.retain(on_level);
    let kept: std::collections::HashSet<&str> = raw.areas.iter().map(|a| a.id.as_str()).collect();
    let doors = std::mem::take(&mut raw.doors);
    raw.doors = doors
        .into_iter()
        .filter(|(a, b)| kept.contains(a.as_str()) && kept.contains(b.as_str()))
        .collect();
    if raw.start.as_deref().is_some_and(|s| !kept.contains(s)) {
        raw.start = None;
    }
    raw.name = format!("{} (level {wanted})", raw.name);
    Ok(raw)
}

/// Reads a native `.ron` map.
pub fn load_ron(path: &Path) -> Result<RawMap, MapError> {
    let text = crate::limits::read_regular_text(path, crate::limits::HARD_MAX_READ_BYTES).map_err(
        |source| MapError::Io {
            path: path.display().to_string(),
            source,
        },
    )?;
    parse_ron(&text, &path.display().to_string())
}

/// Parses native RON map text; `name` is used in messages.
pub fn parse_ron(text: &str, name: &str) -> Result<RawMap, MapError> {
    ron::from_str(text).map_err(|e| {
        let offset = crate::rules::offset_of(text, e.span.start.line, e.span.start.col);
        MapError::Syntax {
            path: name.into(),
            format: "RON",
            message: format!("{} (at {}:{})", e.code, e.span.start.line, e.span.start.col),
            src: miette::NamedSource::new(name, text.to_string()),
            span: Some((offset, 1).into()),
            help: Some("see maps/office.ron for the format: (name: \"...\", areas: [(id: \"...\", category: \"...\", polygon: [(x, y), ...])])".into()),
        }
    })
}

/// The area a robot standing at `p` (map metres) is in: the smallest containing it.
pub fn area_at(map: &Map, p: P2) -> Option<usize> {
    map.within_box(p, p, 0.0)
        .into_iter()
        .filter(|&i| map.contains(i, &p))
        .min_by(|&a, &b| map.areas[a].size.total_cmp(&map.areas[b].size))
}
