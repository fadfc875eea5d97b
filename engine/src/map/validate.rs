//! Validation of one area's rings and derivation of its geometry, shared by the loader
//! ([`super::Map::from_raw`]) and `beliefnav check`, so that both refuse the same polygons with
//! the same words whatever format the map came in.

use super::geometry::{self, Shape, P2};
use super::raw::{Pt, RawArea};

/// Why an area's geometry was refused: a stable code (`beliefnav::check::...`), the message and
/// how to fix it.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    pub code: &'static str,
    pub message: String,
    pub help: String,
}

fn problem(code: &'static str, message: String, help: impl Into<String>) -> Problem {
    Problem {
        code,
        message,
        help: help.into(),
    }
}

/// An area's geometry once its rings passed the checks.
#[derive(Debug, Clone)]
pub(crate) struct AreaGeometry {
    pub shapes: Vec<Shape>,
    pub size: f64,
    pub centroid: P2,
    pub lo: P2,
    pub hi: P2,
    /// A point inside the area, away from its walls.
    pub goal: P2,
}

/// Validates and normalises one ring: finite, at least 3 distinct corners, not crossing
/// itself, not flat; counter-clockwise on return.
pub(crate) fn ring(points: &[Pt], id: &str, what: &str) -> Result<Vec<P2>, Problem> {
    let mut ring: Vec<P2> = points.iter().map(|&(x, y)| P2::new(x, y)).collect();
    if let Some(bad) = ring.iter().find(|p| !p.x.is_finite() || !p.y.is_finite()) {
        let message = format!(
            "area `{id}`: {what} has a non-finite point ({}, {})",
            bad.x, bad.y
        );
        return Err(problem(
            "beliefnav::check::non_finite",
            message,
            "coordinates must be numbers in metres",
        ));
    }
    // Tolerate a closed ring (first point repeated) and repeated consecutive points.
    ring.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
    if ring.len() > 1 && (ring[0] - ring[ring.len() - 1]).norm() < 1e-9 {
        ring.pop();
    }
    if ring.len() < 3 {
        let message = format!("area `{id}`: {what} has {} distinct point(s)", ring.len());
        return Err(problem(
            "beliefnav::check::degenerate",
            message,
            "a polygon needs at least 3 distinct corners",
        ));
    }
    // Before the area test: a symmetric bow tie has zero signed area but is no sliver.
    if !collinear(&ring) && geometry::self_intersects(&ring) {
        let message = format!("area `{id}`: {what} crosses itself");
        return Err(problem(
            "beliefnav::check::self_intersection",
            message,
            "list the corners in order around the polygon (a crossing makes a bow tie)",
        ));
    }
    if geometry::signed_area(&ring).abs() < 1e-6 {
        let message = format!("area `{id}`: {what} has zero area");
        return Err(problem(
            "beliefnav::check::degenerate",
            message,
            "the corners are collinear or repeated; fix the polygon",
        ));
    }
    if geometry::signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    Ok(ring)
}

/// Whether all points lie on one line (within a micrometre).
fn collinear(ring: &[P2]) -> bool {
    let o = ring[0];
    let Some(far) = ring
        .iter()
        .max_by(|a, b| (*a - o).norm().total_cmp(&(*b - o).norm()))
    else {
        return true;
    };
    let d = far - o;
    let len = d.norm();
    len < 1e-9 || ring.iter().all(|p| d.perp(&(p - o)).abs() / len < 1e-6)
}

/// Where a hole lies relative to its polygon.
fn hole_problem(outer: &[P2], hole: &[P2], id: &str, k: usize) -> Option<Problem> {
    let shell = Shape {
        outer: outer.to_vec(),
        holes: Vec::new(),
    };
    // Corners on the outline (a hole touching the wall at a point) are neither in nor out.
    let off = |p: &P2| shell.boundary_distance(p) > 1e-6;
    // A sample of corners is enough to tell "outside" from "across"; it keeps huge holes cheap.
    let step = (hole.len() / 256).max(1);
    let sample = hole.iter().step_by(step);
    let (mut inside, mut outside) = (0usize, 0usize);
    for p in sample.filter(|p| off(p)) {
        if shell.contains(p) {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    let help = "a hole (a courtyard, a shaft) must lie wholly inside the outer ring of its polygon";
    if outside > 0 && inside == 0 && !geometry::rings_meet(outer, hole) {
        let message = format!("area `{id}`: hole #{k} lies outside its polygon");
        return Some(problem("beliefnav::check::hole_outside", message, help));
    }
    if outside > 0 {
        let message = format!("area `{id}`: hole #{k} crosses the outline of its polygon");
        return Some(problem("beliefnav::check::hole_crossing", message, help));
    }
    None
}

/// Checks an area's rings and derives its geometry. `max_vertices` bounds the corners of all its
/// rings together, so that no single area can make loading slow.
pub(crate) fn area_geometry(
    a: &RawArea,
    max_vertices: usize,
    north: &nalgebra::Vector2<f64>,
) -> Result<AreaGeometry, Problem> {
    let corners = a.polygon.len()
        + a.holes.iter().map(Vec::len).sum::<usize>()
        + a.parts.iter().map(Vec::len).sum::<usize>();
    if corners > max_vertices {
        let message = format!(
            "area `{}` has {corners} corners; at most {max_vertices} are accepted",
            a.id
        );
        return Err(problem(
            "beliefnav::check::too_many_vertices",
            message,
            "simplify the outline (e.g. `ogr2ogr -simplify 0.05` or QGIS Simplify; 5 cm is plenty for navigation), or raise `map.max_vertices` in the rule file",
        ));
    }
    let outer = ring(&a.polygon, &a.id, "polygon")?;
    let mut holes = Vec::with_capacity(a.holes.len());
    for (k, h) in a.holes.iter().enumerate() {
        let h = ring(h, &a.id, &format!("hole #{k}"))?;
        if let Some(p) = hole_problem(&outer, &h, &a.id, k) {
            return Err(p);
        }
        holes.push(h);
    }
    let mut shapes = vec![Shape { outer, holes }];
    for (k, p) in a.parts.iter().enumerate() {
        shapes.push(Shape {
            outer: ring(p, &a.id, &format!("part #{k}"))?,
            holes: Vec::new(),
        });
    }
    let mut size = 0.0;
    let mut moment = nalgebra::Vector2::zeros();
    for s in &shapes {
        let Some((area, c)) = s.centroid() else {
            let message = format!(
                "area `{}` has no surface left once its holes are cut out",
                a.id
            );
            return Err(problem(
                "beliefnav::check::degenerate",
                message,
                "holes must be smaller than the polygon",
            ));
        };
        size += area;
        moment += c.coords * area;
    }
    let centroid = P2::from(moment / size);
    let Some(goal) = geometry::interior_point(&shapes, &centroid, north) else {
        let message = format!("area `{}`: no interior point found", a.id);
        return Err(problem(
            "beliefnav::check::degenerate",
            message,
            "check that the polygon is not a sliver",
        ));
    };
    let (mut lo, mut hi) = geometry::bounds(&shapes[0].outer);
    for s in &shapes[1..] {
        let (l, h) = geometry::bounds(&s.outer);
        lo = lo.inf(&l);
        hi = hi.sup(&h);
    }
    Ok(AreaGeometry {
        shapes,
        size,
        centroid,
        lo,
        hi,
        goal,
    })
}
