//! A place drawn as several areas: the pieces of one corridor. Two areas are pieces of one place
//! when they share a wall, or when they bear the same name and share a neighbour: the west
//! hallway drawn as two pieces either side of the corridor crossing it is one hallway. What the
//! point of "halfway up the west hallway" and "three metres past X along the corridor" are
//! measured on is the whole place, along its long axis ([`Axis`]).

use nalgebra::Vector2;

use super::Context;
use crate::map::geometry::P2;
use crate::map::Map;

/// Whether `a` and `b` bear the same (non-empty) name, case aside.
fn same_name(map: &Map, a: usize, b: usize) -> bool {
    match (&map.areas[a].name, &map.areas[b].name) {
        (Some(x), Some(y)) => !x.trim().is_empty() && x.trim().eq_ignore_ascii_case(y.trim()),
        _ => false,
    }
}

/// Whether `a` and `b` are pieces of one place: they share a wall, or a name and a neighbour.
fn joined(map: &Map, a: usize, b: usize) -> bool {
    let touching = |x: usize, y: usize| map.touching[x].iter().any(|t| t.0 == y);
    touching(a, b)
        || (same_name(map, a, b) && map.touching[a].iter().any(|t| t.0 != b && touching(b, t.0)))
}

/// The support split into places ([`joined`] pieces), each in support order.
pub(crate) fn parts(cx: &Context, support: &[(usize, f64)]) -> Vec<Vec<(usize, f64)>> {
    let mut part = vec![usize::MAX; support.len()];
    let mut out: Vec<Vec<usize>> = Vec::new();
    for start in 0..support.len() {
        if part[start] != usize::MAX {
            continue;
        }
        let id = out.len();
        part[start] = id;
        let mut stack = vec![start];
        let mut members = Vec::new();
        while let Some(k) = stack.pop() {
            members.push(k);
            for m in 0..support.len() {
                if part[m] == usize::MAX && joined(cx.map, support[k].0, support[m].0) {
                    part[m] = id;
                    stack.push(m);
                }
            }
        }
        members.sort_unstable();
        out.push(members);
    }
    out.into_iter()
        .map(|ks| ks.into_iter().map(|k| support[k]).collect())
        .collect()
}

/// Area `j` and the areas of its name joined to it, piece by piece: the whole corridor `j` is a
/// piece of. An area with no name is a place of its own.
pub(crate) fn whole(map: &Map, j: usize) -> Vec<usize> {
    let mut out = vec![j];
    let mut k = 0;
    while k < out.len() {
        let here = out[k];
        // Pieces share a wall or a neighbour: the areas within two walls of `here`.
        let near = map.touching[here]
            .iter()
            .flat_map(|t| std::iter::once(t.0).chain(map.touching[t.0].iter().map(|u| u.0)));
        let new: Vec<usize> = near
            .filter(|&m| !out.contains(&m) && same_name(map, j, m) && joined(map, here, m))
            .collect();
        for m in new {
            if !out.contains(&m) {
                out.push(m);
            }
        }
        k += 1;
    }
    out.sort_unstable();
    out
}

/// A place filling less of its axis's box than this has arms (an H or an L drawn as one area;
/// bench/points.py's `STRAIGHT`): its one long axis is no arm's.
const ARMS: f64 = 0.5;

/// How far (metres) a room may lie from the corridor it lines: a wall's thickness, as real maps
/// leave between a room and its corridor.
pub(crate) const BESIDE: f64 = 1.0;

/// The grid [`Axis::local`] samples has this many points from the centre to the edge of its disk.
const LOCAL_STEPS: f64 = 8.0;

/// Fewer grid points than this in the disk: too little of the place to give it an axis.
const LOCAL_MIN: usize = 12;

/// The long axis of a place: the principal axis `u` of its outline's corners, through the
/// middle of its extent across `u`, and the extent `[lo, hi]` along `u`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    origin: P2,
    pub u: Vector2<f64>,
    across: Vector2<f64>,
    middle_across: f64,
    /// The extent across `u`.
    width: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Axis {
    /// The axis of the areas `areas`; `None` for fewer than two corners.
    pub fn of(map: &Map, areas: &[usize]) -> Option<Axis> {
        Axis::through(&corners(map, areas))
    }

    /// The axis of the part of `areas` within `radius` of `near`, from a grid of points inside
    /// them: the arm `near` lies by of a hall drawn as one H- or L-shaped area, whose own long
    /// axis is no arm's. `None` when fewer than [`LOCAL_MIN`] grid points fall in that part.
    /// With it, whether the part is straight (fills [`ARMS`] of its axis's box; not by a
    /// junction).
    pub fn local(map: &Map, areas: &[usize], near: P2, radius: f64) -> Option<(Axis, bool)> {
        let step = radius / LOCAL_STEPS;
        let n = (2.0 * LOCAL_STEPS) as i32;
        // Only the grid's points in the places' boxes are tested against their outlines.
        let in_box = |p: &P2| {
            areas.iter().any(|&j| {
                let (lo, hi) = (map.areas[j].lo, map.areas[j].hi);
                p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
            })
        };
        // The grid runs east and north of the map's own north, so a map turned with its north
        // is sampled at the same places.
        let (east, north) = (map.direction(0.0), map.direction(90.0));
        let pts: Vec<P2> = (0..=n)
            .flat_map(|a| (0..=n).map(move |b| (a, b)))
            .map(|(a, b)| {
                near + east * (f64::from(a) * step - radius)
                    + north * (f64::from(b) * step - radius)
            })
            .filter(|p| {
                (p - near).norm() <= radius
                    && in_box(p)
                    && areas.iter().any(|&j| map.contains(j, p))
            })
            .collect();
        if pts.len() < LOCAL_MIN {
            return None;
        }
        let axis = Axis::through(&pts)?;
        // Each point stands for a cell of the grid; half a cell more either way for the edges.
        let boxed = (axis.hi - axis.lo + step) * (axis.width + step);
        let fill = pts.len() as f64 * step * step / boxed;
        Some((axis, fill >= ARMS))
    }

    /// The principal axis of `pts`, their extent along it and across.
    fn through(pts: &[P2]) -> Option<Axis> {
        let (origin, u) = super::principal_axis(pts)?;
        let across = Vector2::new(-u.y, u.x);
        let extent = |v: &Vector2<f64>| {
            pts.iter()
                .map(|p| (p - origin).dot(v))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        };
        let ((lo, hi), (b0, b1)) = (extent(&u), extent(&across));
        Some(Axis {
            origin,
            u,
            across,
            middle_across: (b0 + b1) / 2.0,
            width: b1 - b0,
            lo,
            hi,
        })
    }

    /// Whether the places fill [`ARMS`] of the box the axis spans: a straight corridor, not a
    /// hall drawn with arms (an H or an L), whose long axis is no one arm's.
    pub fn straight(&self, map: &Map, areas: &[usize]) -> bool {
        self.fill(map, areas) >= ARMS
    }

    /// How much of the box the axis spans (its extent along and across) the places fill: near
    /// 1 for a straight corridor, under a half for a hall drawn with arms.
    fn fill(&self, map: &Map, areas: &[usize]) -> f64 {
        let boxed = (self.hi - self.lo) * self.width;
        if boxed <= 0.0 {
            return 1.0;
        }
        let area: f64 = areas
            .iter()
            .flat_map(|&i| map.areas[i].shapes.iter())
            .map(|s| s.area())
            .sum();
        area / boxed
    }

    /// The compass direction (degrees) along the axis nearest to `angle`, for a long straight
    /// place (at least twice as long as wide, filling half its box) and a direction within 60
    /// degrees of its axis: "the east end" of a corridor drawn askew is the end of its axis, the
    /// middle of its end wall, not its eastmost corner. `None` otherwise.
    pub fn end_towards(map: &Map, i: usize, angle: f64) -> Option<f64> {
        let axis = Axis::of(map, &[i])?;
        let long = axis.hi - axis.lo >= 2.0 * axis.width && axis.straight(map, &[i]);
        let cos = axis.u.dot(&map.direction(angle));
        if !long || cos.abs() < 0.5 {
            return None;
        }
        let u = axis.u * cos.signum();
        Some(super::facing::compass(map, u.y.atan2(u.x).to_degrees()))
    }

    /// The position of `p` along the axis.
    pub fn t(&self, p: &P2) -> f64 {
        (p - self.origin).dot(&self.u)
    }

    /// The unit vector across the axis.
    pub fn across(&self) -> Vector2<f64> {
        self.across
    }

    /// How far `p` lies across the axis from its middle line, along [`Axis::across`].
    pub fn off(&self, p: &P2) -> f64 {
        (p - self.origin).dot(&self.across) - self.middle_across
    }

    /// The point of the axis at position `t`.
    pub fn at(&self, t: f64) -> P2 {
        self.origin + self.u * t + self.across * self.middle_across
    }

    /// The extent of area `i`'s outline along the axis.
    pub fn extent_of(&self, map: &Map, i: usize) -> (f64, f64) {
        corners(map, &[i])
            .iter()
            .map(|p| self.t(p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    }
}

/// The outline corners of `areas`.
pub(crate) fn corners(map: &Map, areas: &[usize]) -> Vec<P2> {
    areas
        .iter()
        .flat_map(|&i| map.areas[i].shapes.iter())
        .flat_map(|s| s.outer.iter().copied())
        .collect()
}
