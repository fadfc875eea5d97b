//! What a person sees of an area's outline on the plan: how many corners it has ("the
//! octagonal hall", "the eight-sided lecture theatre") and whether a notch is cut out of it
//! ("the U-shaped stairs", "the L-shaped office"). Both read the outer rings of all the area's
//! parts together, through their convex hull.

use parry2d_f64::transformation::convex_hull;

use super::geometry::{signed_area, Shape, P2};

/// A turn of the hull sharper than this (degrees) is a corner; gentler ones are a wall drawn
/// in several pieces.
const CORNER_TURN: f64 = 20.0;

fn hull(shapes: &[Shape]) -> Vec<P2> {
    let pts: Vec<P2> = shapes
        .iter()
        .flat_map(|s| s.outer.iter().copied())
        .collect();
    if pts.len() < 3 {
        return pts;
    }
    convex_hull(&pts)
}

/// The corners of the area's convex hull: 4 for a rectangle, 8 for an octagon with a notch
/// in one wall (the notch is not on the hull).
pub fn corners(shapes: &[Shape]) -> usize {
    let h = hull(shapes);
    let n = h.len();
    if n < 3 {
        return n;
    }
    (0..n)
        .filter(|&i| {
            let (a, b, c) = (h[(i + n - 1) % n], h[i], h[(i + 1) % n]);
            let (u, v) = (b - a, c - b);
            let turn = u.perp(&v).atan2(u.dot(&v)).abs().to_degrees();
            turn > CORNER_TURN
        })
        .count()
}

/// How much of the area's convex hull the area leaves empty, 0 (convex) to 1: about 0.3 for a
/// U or an L, 0 for a rectangle.
pub fn notch(shapes: &[Shape]) -> f64 {
    let h = hull(shapes);
    let full = signed_area(&h).abs();
    if full <= 0.0 {
        return 0.0;
    }
    let own: f64 = shapes.iter().map(|s| signed_area(&s.outer).abs()).sum();
    (1.0 - own / full).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(pts: &[(f64, f64)]) -> Vec<Shape> {
        vec![Shape {
            outer: pts.iter().map(|&(x, y)| P2::new(x, y)).collect(),
            holes: vec![],
        }]
    }

    #[test]
    fn corners_and_notches_of_plain_outlines() {
        let rect = shape(&[(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (2.0, 2.0), (0.0, 2.0)]);
        assert_eq!(corners(&rect), 4);
        assert!(notch(&rect) < 1e-9);
        let octagon: Vec<(f64, f64)> = (0..8)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                (10.0 * a.cos(), 10.0 * a.sin())
            })
            .collect();
        assert_eq!(corners(&shape(&octagon)), 8);
        let u = shape(&[
            (0.0, 0.0),
            (6.0, 0.0),
            (6.0, 6.0),
            (4.0, 6.0),
            (4.0, 2.0),
            (2.0, 2.0),
            (2.0, 6.0),
            (0.0, 6.0),
        ]);
        assert_eq!(corners(&u), 4);
        assert!((notch(&u) - 8.0 / 36.0).abs() < 1e-9);
    }
}
