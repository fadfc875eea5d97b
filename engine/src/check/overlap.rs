//! Overlap area of two areas: exact, by clipping the triangles of one against the other's
//! (holes by inclusion-exclusion), with a sampling fallback when a ring does not triangulate.

use crate::map::geometry::{bounds, signed_area, Shape, P2};

type Tri = [P2; 3];

/// Rings with more corners than this are not triangulated (ear clipping is quadratic): their
/// overlap is sampled instead, which is plenty for a warning threshold.
const MAX_EXACT_CORNERS: usize = 2000;

/// Square metres shared by two sets of shapes (valid, counter-clockwise rings).
pub(crate) fn overlap_area(a: &[Shape], b: &[Shape]) -> f64 {
    let corners = |s: &Shape| s.outer.len() + s.holes.iter().map(Vec::len).sum::<usize>();
    let mut total = 0.0;
    for sa in a {
        for sb in b {
            let ((la, ha), (lb, hb)) = (bounds(&sa.outer), bounds(&sb.outer));
            let (lo, hi) = (la.sup(&lb), ha.inf(&hb));
            // Boxes that only touch (rooms sharing a wall) share no surface.
            if lo.x >= hi.x || lo.y >= hi.y {
                continue;
            }
            let exact = (corners(sa).max(corners(sb)) <= MAX_EXACT_CORNERS)
                .then(|| shape_overlap(sa, sb))
                .flatten();
            total += match exact {
                Some(x) => x,
                None => sampled(sa, sb),
            };
        }
    }
    total.max(0.0)
}

/// `|A ∩ B|` for `A = OA \ HA`, `B = OB \ HB` with the holes inside their outers:
/// `|OA∩OB| - |HA∩OB| - |OA∩HB| + |HA∩HB|`.
fn shape_overlap(a: &Shape, b: &Shape) -> Option<f64> {
    let (oa, ob) = (triangles(&a.outer)?, triangles(&b.outer)?);
    let mut total = tris_overlap(&oa, &ob);
    let ha: Vec<Vec<Tri>> = a
        .holes
        .iter()
        .map(|h| triangles(h))
        .collect::<Option<_>>()?;
    let hb: Vec<Vec<Tri>> = b
        .holes
        .iter()
        .map(|h| triangles(h))
        .collect::<Option<_>>()?;
    for h in &ha {
        total -= tris_overlap(h, &ob);
    }
    for h in &hb {
        total -= tris_overlap(&oa, h);
    }
    for x in &ha {
        for y in &hb {
            total += tris_overlap(x, y);
        }
    }
    Some(total)
}

/// Ear-clipped triangles of a ring, counter-clockwise; `None` when they do not cover it.
fn triangles(ring: &[P2]) -> Option<Vec<Tri>> {
    let shape = Shape {
        outer: ring.to_vec(),
        holes: Vec::new(),
    };
    let tris: Vec<Tri> = shape
        .triangles()
        .into_iter()
        .map(|[p, q, r]| {
            if signed_area(&[p, q, r]) < 0.0 {
                [p, r, q]
            } else {
                [p, q, r]
            }
        })
        .collect();
    let want = signed_area(ring).abs();
    let got: f64 = tris.iter().map(|t| signed_area(t)).sum();
    ((got - want).abs() <= 1e-6 * want.max(1.0)).then_some(tris)
}

fn tris_overlap(a: &[Tri], b: &[Tri]) -> f64 {
    let boxes_b: Vec<(P2, P2)> = b.iter().map(|t| bounds(t)).collect();
    let mut total = 0.0;
    for ta in a {
        let (lo, hi) = bounds(ta);
        for (tb, (l, h)) in b.iter().zip(&boxes_b) {
            if lo.x < h.x && l.x < hi.x && lo.y < h.y && l.y < hi.y {
                total += clipped_area(ta, tb);
            }
        }
    }
    total
}

/// Area of triangle `a` clipped by the counter-clockwise triangle `b` (Sutherland-Hodgman).
fn clipped_area(a: &Tri, b: &Tri) -> f64 {
    let mut poly: Vec<P2> = a.to_vec();
    for k in 0..3 {
        let (p, q) = (b[k], b[(k + 1) % 3]);
        let side = |x: &P2| (q - p).perp(&(x - p));
        let mut out = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let (c, d) = (poly[i], poly[(i + 1) % poly.len()]);
            let (sc, sd) = (side(&c), side(&d));
            if sc >= 0.0 {
                out.push(c);
            }
            if (sc >= 0.0) != (sd >= 0.0) {
                let t = sc / (sc - sd);
                out.push(c + (d - c) * t);
            }
        }
        poly = out;
        if poly.len() < 3 {
            return 0.0;
        }
    }
    signed_area(&poly).max(0.0)
}

/// Fallback: the shared length of `N` horizontal scan lines across the common bounding box,
/// integrated (midpoint rule); linear in the corners per line, so huge rings stay cheap.
fn sampled(a: &Shape, b: &Shape) -> f64 {
    const N: usize = 128;
    let ((la, ha), (lb, hb)) = (bounds(&a.outer), bounds(&b.outer));
    let (lo, hi) = (la.sup(&lb), ha.inf(&hb));
    if lo.x >= hi.x || lo.y >= hi.y {
        return 0.0;
    }
    let dy = (hi.y - lo.y) / N as f64;
    let mut total = 0.0;
    for j in 0..N {
        let y = lo.y + dy * (j as f64 + 0.5);
        let (ca, cb) = (a.crossings(1, y), b.crossings(1, y));
        for x in ca.chunks_exact(2) {
            for z in cb.chunks_exact(2) {
                let shared = x[1].min(z[1]) - x[0].max(z[0]);
                total += shared.max(0.0) * dy;
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P2> {
        vec![
            P2::new(x0, y0),
            P2::new(x1, y0),
            P2::new(x1, y1),
            P2::new(x0, y1),
        ]
    }

    fn shape(outer: Vec<P2>, holes: Vec<Vec<P2>>) -> Vec<Shape> {
        vec![Shape { outer, holes }]
    }

    #[test]
    fn rectangles_l_shapes_and_holes() {
        let a = shape(rect(0.0, 0.0, 10.0, 10.0), vec![]);
        let b = shape(rect(5.0, 5.0, 15.0, 15.0), vec![]);
        assert!((overlap_area(&a, &b) - 25.0).abs() < 1e-9);
        let touching = shape(rect(10.0, 0.0, 20.0, 10.0), vec![]);
        assert!(overlap_area(&a, &touching) < 1e-9);
        // An L (concave) over a square.
        let l = vec![
            P2::new(0.0, 0.0),
            P2::new(4.0, 0.0),
            P2::new(4.0, 1.0),
            P2::new(1.0, 1.0),
            P2::new(1.0, 4.0),
            P2::new(0.0, 4.0),
        ];
        let sq = shape(rect(0.0, 0.0, 2.0, 2.0), vec![]);
        assert!((overlap_area(&shape(l, vec![]), &sq) - 3.0).abs() < 1e-9);
        let ring = shape(rect(0.0, 0.0, 10.0, 10.0), vec![rect(2.0, 2.0, 8.0, 8.0)]);
        let inner = shape(rect(3.0, 3.0, 4.0, 4.0), vec![]);
        assert!(overlap_area(&ring, &inner) < 1e-9);
        assert!((overlap_area(&ring, &b) - (25.0 - 9.0)).abs() < 1e-9);
        assert!((sampled(&a[0], &b[0]) - 25.0).abs() < 1e-6);
    }
}
