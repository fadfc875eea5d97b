//! The separate parts of a plan: groups of areas no gap divides, such as the buildings of a
//! campus level drawn as islands ("the top-left building", "the southernmost block").
//!
//! Two areas are in one part when they share a wall or lie within `JOIN` metres of each other
//! (a wall's thickness, or an area drawn inside another), on the same level. Most plans are
//! one part; the evaluator reads a building word as a part only when the plan has several
//! (eval/parts.rs).

use super::geometry::P2;
use super::Map;

/// How close two areas must come to be one part (metres): a thick wall between two rooms of
/// one building, not the courtyard between two buildings.
const JOIN: f64 = 1.0;

/// Each area's part, and each part's areas.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Parts {
    /// Part index of each area.
    pub of: Vec<usize>,
    /// Areas of each part, in map order; parts in the order of their first area.
    pub members: Vec<Vec<usize>>,
    /// Floor area of each part (square metres).
    pub size: Vec<f64>,
    /// Centre of each part: its areas' centroids weighted by their size.
    pub centre: Vec<P2>,
}

impl Parts {
    pub fn of_map(map: &Map) -> Parts {
        let n = map.len();
        let mut root: Vec<usize> = (0..n).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        let join = |root: &mut [usize], i: usize, j: usize| {
            let (a, b) = (find(root, i), find(root, j));
            if a != b {
                root[a.max(b)] = a.min(b);
            }
        };
        for i in 0..n {
            for t in &map.touching[i] {
                join(&mut root, i, t.0);
            }
        }
        // Only then the polygon gaps, and only between areas not yet in one part: the gap is
        // the costly test, and most neighbours share a wall.
        for i in 0..n {
            for j in map.around(i, JOIN) {
                if j > i
                    && find(&mut root, i) != find(&mut root, j)
                    && map.gap_within(i, j, JOIN).is_some()
                {
                    join(&mut root, i, j);
                }
            }
        }
        let mut index = vec![usize::MAX; n];
        let mut members: Vec<Vec<usize>> = Vec::new();
        let of: Vec<usize> = (0..n)
            .map(|i| {
                let r = find(&mut root, i);
                if index[r] == usize::MAX {
                    index[r] = members.len();
                    members.push(Vec::new());
                }
                members[index[r]].push(i);
                index[r]
            })
            .collect();
        let size: Vec<f64> = members
            .iter()
            .map(|m| m.iter().map(|&j| map.areas[j].size).sum())
            .collect();
        let centre = members
            .iter()
            .zip(&size)
            .map(|(m, &s)| {
                let sum: nalgebra::Vector2<f64> = m
                    .iter()
                    .map(|&j| map.areas[j].centroid.coords * map.areas[j].size)
                    .sum();
                P2::from(sum / s.max(f64::MIN_POSITIVE))
            })
            .collect();
        Parts {
            of,
            members,
            size,
            centre,
        }
    }
}
