//! The building's outline as geometry: the pieces of area walls with nothing mapped beyond
//! them, found once per map (the world keeps them) for the relations in
//! `relations/outline.rs`, which say what the rule is for.

use nalgebra::Vector2;

use crate::map::geometry::P2;
use crate::map::Map;

/// Longest piece a wall segment is cut into, metres.
pub(crate) const PIECE: f64 = 1.0;

/// One piece of the outline.
#[derive(Debug, Clone)]
pub(crate) struct Piece {
    pub a: P2,
    pub b: P2,
    /// Unit normal pointing out of the building.
    pub out: Vector2<f64>,
    /// The area whose wall it is.
    pub area: usize,
}

impl Piece {
    pub fn mid(&self) -> P2 {
        P2::from((self.a.coords + self.b.coords) / 2.0)
    }

    /// Distance from `p` to the piece.
    pub fn distance(&self, p: &P2) -> f64 {
        let d = self.b - self.a;
        let len2 = d.norm_squared();
        let t = if len2 > 0.0 {
            ((p - self.a).dot(&d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (self.a + d * t)).norm()
    }
}

/// Every outline piece of the map.
pub(crate) fn whole(map: &Map, probe: f64) -> Vec<Piece> {
    let mut out = Vec::new();
    for (i, a) in map.areas.iter().enumerate() {
        for shape in &a.shapes {
            for ring in std::iter::once(&shape.outer).chain(&shape.holes) {
                for k in 0..ring.len() {
                    let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
                    let Some(n) = map.outward_normal(i, p, q) else {
                        continue;
                    };
                    let pieces = ((q - p).norm() / PIECE).ceil().clamp(1.0, 64.0) as usize;
                    for s in 0..pieces {
                        let a0 = p + (q - p) * (s as f64 / pieces as f64);
                        let b0 = p + (q - p) * ((s + 1) as f64 / pieces as f64);
                        let m = P2::from((a0.coords + b0.coords) / 2.0);
                        let covered = [0.5 * probe, probe].iter().any(|d| {
                            let x = m + n * *d;
                            map.within_box(x, x, 0.0)
                                .into_iter()
                                .any(|j| j != i && map.same_level(i, j) && map.contains(j, &x))
                        });
                        if !covered {
                            out.push(Piece {
                                a: a0,
                                b: b0,
                                out: n,
                                area: i,
                            });
                        }
                    }
                }
            }
        }
    }
    out
}
