//! Polygon geometry in metres: areas, centroids, distances, shared walls, interior points.
//!
//! Point-in-polygon, point-to-segment distance and triangulation come from parry2d; what parry
//! has no call for (polygon-to-polygon gap, shared wall length) is built here from those pieces.

use nalgebra::{Point2, Vector2};
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::{Segment, TriMesh};
use parry2d_f64::utils::point_in_poly2d;

pub type P2 = Point2<f64>;

/// One polygon part: an outer ring and its holes, counter-clockwise, not closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    pub outer: Vec<P2>,
    pub holes: Vec<Vec<P2>>,
}

/// Signed area of a ring (positive when counter-clockwise).
pub fn signed_area(ring: &[P2]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

/// Area-weighted centroid of a ring and its signed area.
fn ring_moments(ring: &[P2]) -> (f64, Vector2<f64>) {
    let n = ring.len();
    let mut a = 0.0;
    let mut c = Vector2::zeros();
    // Relative to the first vertex: avoids cancellation with large projected coordinates.
    let o = ring[0];
    for i in 0..n {
        let p = ring[i] - o;
        let q = ring[(i + 1) % n] - o;
        let cross = p.x * q.y - q.x * p.y;
        a += cross;
        c += (p + q) * cross;
    }
    let area = a / 2.0;
    if area.abs() < 1e-12 {
        return (0.0, o.coords);
    }
    (area, o.coords + c / (6.0 * area))
}

impl Shape {
    pub fn area(&self) -> f64 {
        signed_area(&self.outer).abs()
            - self.holes.iter().map(|h| signed_area(h).abs()).sum::<f64>()
    }

    /// Area-weighted centroid with holes subtracted; `None` for a degenerate shape.
    pub fn centroid(&self) -> Option<(f64, P2)> {
        let (a0, c0) = ring_moments(&self.outer);
        let mut area = a0.abs();
        let mut moment = c0 * a0.abs();
        for h in &self.holes {
            let (ah, ch) = ring_moments(h);
            area -= ah.abs();
            moment -= ch * ah.abs();
        }
        (area > 1e-9).then(|| (area, P2::from(moment / area)))
    }

    pub fn contains(&self, p: &P2) -> bool {
        point_in_poly2d(p, &self.outer) && !self.holes.iter().any(|h| point_in_poly2d(p, h))
    }

    /// All boundary segments, outer and holes.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + '_ {
        std::iter::once(&self.outer)
            .chain(self.holes.iter())
            .flat_map(|r| (0..r.len()).map(move |i| Segment::new(r[i], r[(i + 1) % r.len()])))
    }

    /// Distance from `p` to the boundary.
    pub fn boundary_distance(&self, p: &P2) -> f64 {
        self.segments()
            .map(|s| s.distance_to_local_point(p, true))
            .fold(f64::INFINITY, f64::min)
    }

    /// Closest point of the shape (interior included) to `p`.
    pub fn closest_point(&self, p: &P2) -> P2 {
        if self.contains(p) {
            return *p;
        }
        let mut best = (f64::INFINITY, *p);
        for s in self.segments() {
            let proj = s.project_local_point(p, true);
            let d = (proj.point - p).norm();
            if d < best.0 {
                best = (d, proj.point);
            }
        }
        best.1
    }

    /// Triangles of the outer ring (ear clipping); holes are not cut out.
    pub fn triangles(&self) -> Vec<[P2; 3]> {
        let Some(mesh) = TriMesh::from_polygon(self.outer.clone()) else {
            return Vec::new();
        };
        mesh.triangles().map(|t| [t.a, t.b, t.c]).collect()
    }
}

/// Smallest distance between two sets of shapes: 0 when they touch or overlap.
pub fn gap(a: &[Shape], b: &[Shape]) -> f64 {
    let mut best = f64::INFINITY;
    for sa in a {
        for sb in b {
            // Containment without boundary contact.
            if sb.outer.first().is_some_and(|p| sa.contains(p))
                || sa.outer.first().is_some_and(|p| sb.contains(p))
            {
                return 0.0;
            }
            for s in sa.segments() {
                for t in sb.segments() {
                    best = best.min(segment_distance(&s, &t));
                    if best <= 0.0 {
                        return 0.0;
                    }
                }
            }
        }
    }
    best
}

fn segment_distance(s: &Segment, t: &Segment) -> f64 {
    if parry2d_f64::utils::segments_intersection2d(&s.a, &s.b, &t.a, &t.b, 1e-9).is_some() {
        return 0.0;
    }
    [
        s.distance_to_local_point(&t.a, true),
        s.distance_to_local_point(&t.b, true),
        t.distance_to_local_point(&s.a, true),
        t.distance_to_local_point(&s.b, true),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

/// Length of wall two shapes share (collinear overlapping edges within `tol`) and the midpoint
/// of the longest shared piece, where a door would be.
pub fn shared_wall(a: &[Shape], b: &[Shape], tol: f64) -> (f64, Option<P2>) {
    let mut total = 0.0;
    let mut best: Option<(f64, P2)> = None;
    for sa in a {
        for sb in b {
            for s in sa.segments() {
                let d = s.b - s.a;
                let len = d.norm();
                if len < 1e-9 {
                    continue;
                }
                let u = d / len;
                for t in sb.segments() {
                    // Both ends of t within tol of the line through s: collinear.
                    let off = |p: &P2| {
                        let w = p - s.a;
                        (w.x * u.y - w.y * u.x).abs()
                    };
                    if off(&t.a) > tol || off(&t.b) > tol {
                        continue;
                    }
                    let (ta, tb) = ((t.a - s.a).dot(&u), (t.b - s.a).dot(&u));
                    let lo = ta.min(tb).max(0.0);
                    let hi = ta.max(tb).min(len);
                    if hi - lo > 1e-6 {
                        total += hi - lo;
                        let mid = s.a + u * ((lo + hi) / 2.0);
                        // Of pieces as long as each other (to a nanometre) the first in ring
                        // order: rounding after a turn must not move the door.
                        if best.is_none_or(|(l, _)| hi - lo > l + 1e-9) {
                            best = Some((hi - lo, mid));
                        }
                    }
                }
            }
        }
    }
    (total, best.map(|b| b.1))
}

/// Whether a ring crosses itself (non-adjacent edges intersect).
///
/// Edges are tested only against the edges whose boxes meet theirs (a BVH), so a ring of a
/// hundred thousand corners is checked in well under a second instead of the all-pairs minutes.
pub fn self_intersects(ring: &[P2]) -> bool {
    let n = ring.len();
    if n < 4 {
        return false;
    }
    let index = SegmentIndex::new(ring);
    (0..n).any(|i| {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        index.near(&a, &b).any(|j| {
            if j <= i || (j + 1) % n == i || j == (i + 1) % n {
                return false;
            }
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            parry2d_f64::utils::segments_intersection2d(&a, &b, &c, &d, 1e-12).is_some()
        })
    })
}

/// Whether an edge of ring `a` meets an edge of ring `b`.
pub fn rings_meet(a: &[P2], b: &[P2]) -> bool {
    let index = SegmentIndex::new(b);
    let n = a.len();
    (0..n).any(|i| {
        let (p, q) = (a[i], a[(i + 1) % n]);
        index.near(&p, &q).any(|j| {
            let (c, d) = (b[j], b[(j + 1) % b.len()]);
            parry2d_f64::utils::segments_intersection2d(&p, &q, &c, &d, 1e-12).is_some()
        })
    })
}

/// The edges of a closed ring in a BVH of their bounding boxes.
struct SegmentIndex {
    bvh: parry2d_f64::partitioning::Bvh,
}

impl SegmentIndex {
    fn new(ring: &[P2]) -> Self {
        let n = ring.len();
        let boxes: Vec<parry2d_f64::bounding_volume::Aabb> = (0..n)
            .map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                parry2d_f64::bounding_volume::Aabb::new(a.inf(&b), a.sup(&b))
            })
            .collect();
        let bvh = parry2d_f64::partitioning::Bvh::from_leaves(
            parry2d_f64::partitioning::BvhBuildStrategy::Binned,
            &boxes,
        );
        SegmentIndex { bvh }
    }

    /// Edges whose boxes meet the box of segment `[a, b]` (grown by a hair for rounding).
    fn near(&self, a: &P2, b: &P2) -> impl Iterator<Item = usize> + '_ {
        let eps = Vector2::new(1e-9, 1e-9);
        let aabb = parry2d_f64::bounding_volume::Aabb::new(a.inf(b) - eps, a.sup(b) + eps);
        self.bvh
            .intersect_aabb(&aabb)
            .map(|j| j as usize)
            .collect::<Vec<_>>()
            .into_iter()
    }
}

/// A point guaranteed inside the shapes, as far from walls as cheaply found: the centroid when it
/// is inside and clear, else the best midpoint of the inside stretches of a few horizontal and
/// vertical scan lines.
///
/// Scan lines always cross a polygon's interior (its projection on either axis is an interval),
/// holes included, so a ring corridor around a courtyard gets a point in the middle of the
/// corridor; the work is linear in the number of corners per candidate.
///
/// `north` (the map's, a unit vector) settles the frame of shapes with no long axis or no
/// lopsided end, so that a map turned together with its north gets the same points, turned.
/// Above this many parts, goal-point candidates are scored within their own part only.
const MAX_PARTS_SCORED_TOGETHER: usize = 32;

pub fn interior_point(shapes: &[Shape], centroid: &P2, north: &Vector2<f64>) -> Option<P2> {
    let inside = |p: &P2| shapes.iter().any(|s| s.contains(p));
    let clearance = |p: &P2| {
        shapes
            .iter()
            .map(|s| s.boundary_distance(p))
            .fold(f64::INFINITY, f64::min)
    };
    let mut candidates: Vec<P2> = Vec::new();
    if inside(centroid) {
        // A centroid well clear of the walls is as good as any probe, and most rooms have one:
        // skipping the search keeps loading a 10,000-area campus fast.
        let size: f64 = shapes.iter().map(Shape::area).sum();
        // A clearance met exactly (a 2 m corridor) must be met after a turn too.
        if clearance(centroid) >= (0.2 * size.max(0.0).sqrt()).min(1.0) - 1e-9 {
            return Some(*centroid);
        }
        candidates.push(*centroid);
    }
    // Scan in the shapes' own frame (their principal axes), so a map turned by any angle gets
    // its goal points turned with it.
    let frame = principal_frame(shapes, centroid, north);
    // Each candidate is scored against every part when there are few; an area of thousands
    // of parts scores each candidate against the part it came from (parts are separate
    // pieces), or every candidate would be measured against every part: 30 s for 4,000.
    let few = shapes.len() <= MAX_PARTS_SCORED_TOGETHER;
    let mut scored: Vec<(f64, P2)> = Vec::new();
    for s in shapes {
        let turned = Shape {
            outer: s.outer.iter().map(|p| frame.to_local(p)).collect(),
            holes: s
                .holes
                .iter()
                .map(|h| h.iter().map(|p| frame.to_local(p)).collect())
                .collect(),
        };
        let mine = turned
            .scan_midpoints()
            .into_iter()
            .map(|p| frame.to_map(&p));
        if few {
            candidates.extend(mine);
        } else {
            scored.extend(
                mine.filter(|p| s.contains(p))
                    .map(|p| (s.boundary_distance(&p), p)),
            );
        }
    }
    if few {
        scored = candidates
            .into_iter()
            .filter(inside)
            .map(|p| (clearance(&p), p))
            .collect();
    } else if let Some(&c) = candidates.first() {
        scored.insert(0, (clearance(&c), c));
    }
    // Of candidates as clear as the clearest (a corridor's midpoints all are), the first found:
    // the scan order is the shape's own, so rounding after a turn cannot pick another one.
    let best = scored.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max);
    scored
        .into_iter()
        .find(|c| c.0 >= best - 1e-7)
        .map(|(_, p)| p)
}

/// A frame centred on a point with its x axis along the shapes' long axis.
struct Frame {
    origin: P2,
    /// Unit x axis of the frame, in map coordinates.
    x: Vector2<f64>,
}

impl Frame {
    fn to_local(&self, p: &P2) -> P2 {
        let d = p - self.origin;
        P2::new(d.dot(&self.x), self.x.perp(&d))
    }

    fn to_map(&self, p: &P2) -> P2 {
        let y = Vector2::new(-self.x.y, self.x.x);
        self.origin + self.x * p.x + y * p.y
    }
}

/// The principal axes of the shapes' outer corners about `centre`: x along the larger spread,
/// its sign towards the side with the larger third moment, so the frame turns with the shapes.
/// Shapes as spread one way as the other (a square) have no such axis: x is the map's north.
/// Symmetric shapes (no larger third moment) point x towards north, or, across north, west
/// of it (north turned a quarter counter-clockwise).
fn principal_frame(shapes: &[Shape], centre: &P2, north: &Vector2<f64>) -> Frame {
    let pts: Vec<Vector2<f64>> = shapes
        .iter()
        .flat_map(|s| s.outer.iter().map(|p| p - centre))
        .collect();
    let cov = pts
        .iter()
        .fold(nalgebra::Matrix2::zeros(), |c, d| c + d * d.transpose());
    let eig = cov.symmetric_eigen();
    let (big, small) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
        (0, 1)
    } else {
        (1, 0)
    };
    let spread = eig.eigenvalues[big].abs().max(1e-12);
    let mut x: Vector2<f64> = eig.eigenvectors.column(big).into_owned();
    if (eig.eigenvalues[big] - eig.eigenvalues[small]).abs() <= 1e-9 * spread
        || !x.norm().is_finite()
    {
        x = *north;
    } else {
        x /= x.norm();
        let skew: f64 = pts.iter().map(|d| d.dot(&x).powi(3)).sum();
        let scale: f64 = pts.iter().map(|d| d.dot(&x).abs().powi(3)).sum();
        let west = Vector2::new(-north.y, north.x);
        let towards = if skew.abs() > 1e-9 * scale {
            skew
        } else if x.dot(north).abs() > 1e-9 {
            x.dot(north)
        } else {
            x.dot(&west)
        };
        if towards < 0.0 {
            x = -x;
        }
    }
    Frame { origin: *centre, x }
}

impl Shape {
    /// Where the line `p[axis] = level` crosses the rings, sorted along the line: the inside
    /// stretches are between the 1st and 2nd, 3rd and 4th... (even-odd rule, holes included).
    pub fn crossings(&self, axis: usize, level: f64) -> Vec<f64> {
        let other = 1 - axis;
        let mut cuts: Vec<f64> = Vec::new();
        for r in std::iter::once(&self.outer).chain(&self.holes) {
            let n = r.len();
            for i in 0..n {
                let (p, q) = (r[i], r[(i + 1) % n]);
                if (p[axis] > level) != (q[axis] > level) {
                    let t = (level - p[axis]) / (q[axis] - p[axis]);
                    cuts.push(p[other] + t * (q[other] - p[other]));
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts
    }

    /// Midpoints of the widest inside stretches of `SCANS` horizontal and vertical lines.
    fn scan_midpoints(&self) -> Vec<P2> {
        const SCANS: usize = 15;
        // An irrational offset keeps the lines off the round coordinates corners sit on.
        const JITTER: f64 = 0.061_803_398_874_989_48;
        let (lo, hi) = bounds(&self.outer);
        let mut out = Vec::new();
        for axis in [1usize, 0] {
            let (from, to) = (lo[axis], hi[axis]);
            for k in 0..SCANS {
                let level = from + (to - from) * (k as f64 + 0.5 + JITTER) / (SCANS as f64 + 1.0);
                let cuts = self.crossings(axis, level);
                let mut stretches: Vec<(f64, f64)> = cuts
                    .chunks_exact(2)
                    .map(|c| (c[1] - c[0], (c[0] + c[1]) / 2.0))
                    .filter(|(w, _)| *w > 0.0)
                    .collect();
                // Widest first; widths equal to a nanometre keep their order along the line, so
                // rounding after a turn cannot swap two equally wide stretches.
                let key = |w: f64| (w / 1e-9).round();
                stretches.sort_by(|a, b| key(b.0).total_cmp(&key(a.0)));
                for (_, mid) in stretches.into_iter().take(3) {
                    out.push(if axis == 1 {
                        P2::new(mid, level)
                    } else {
                        P2::new(level, mid)
                    });
                }
            }
        }
        out
    }
}

/// Axis-aligned bounds of a ring.
pub fn bounds(ring: &[P2]) -> (P2, P2) {
    let mut lo = P2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = P2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in ring {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    (lo, hi)
}

/// Distance from segment `[a, b]` to a set of shapes: 0 when it touches or crosses one.
pub fn segment_gap(a: &P2, b: &P2, shapes: &[Shape]) -> f64 {
    let seg = Segment::new(*a, *b);
    let mut best = f64::INFINITY;
    for s in shapes {
        if s.contains(a) || s.contains(b) {
            return 0.0;
        }
        for t in s.segments() {
            best = best.min(segment_distance(&seg, &t));
            if best <= 0.0 {
                return 0.0;
            }
        }
    }
    best
}
