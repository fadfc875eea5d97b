//! Area-level path planning over the door graph: the paper's depth-first search, and the
//! shortest path by walking distance (centre -> door -> centre), the default.

use petgraph::graph::{NodeIndex, UnGraph};

use crate::map::Map;
use crate::result::Plan;

/// Which search to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Planner {
    #[default]
    Shortest,
    /// The paper's depth-first search: the first path found, neighbours in id order.
    Dfs,
}

impl Planner {
    pub fn name(self) -> &'static str {
        match self {
            Planner::Shortest => "shortest",
            Planner::Dfs => "dfs",
        }
    }
}

/// The door graph of a map: nodes are areas, edges doors weighted by walking length.
pub struct DoorGraph {
    graph: UnGraph<usize, (f64, usize)>,
}

impl DoorGraph {
    pub fn new(map: &Map) -> Self {
        let mut graph = UnGraph::with_capacity(map.len(), map.doors.len());
        for i in 0..map.len() {
            graph.add_node(i);
        }
        for (k, d) in map.doors.iter().enumerate() {
            let (a, b) = (&map.areas[d.a], &map.areas[d.b]);
            let w = (a.goal - d.point).norm() + (d.point - b.goal).norm() + d.cost;
            graph.add_edge(NodeIndex::new(d.a), NodeIndex::new(d.b), (w, k));
        }
        DoorGraph { graph }
    }

    /// Walking distance from `from` to every area (infinite where no door path leads).
    pub fn distances(&self, map: &Map, from: usize) -> Vec<f64> {
        let mut d = vec![f64::INFINITY; map.len()];
        for (n, x) in
            petgraph::algo::dijkstra(&self.graph, NodeIndex::new(from), None, |e| e.weight().0)
        {
            d[n.index()] = x;
        }
        d
    }

    /// Plans from area `from` to area `to`; `None` when no door path joins them.
    pub fn plan(&self, map: &Map, from: usize, to: usize, planner: Planner) -> Option<Plan> {
        let path: Vec<usize> = match planner {
            Planner::Shortest => {
                let (_, nodes) = petgraph::algo::astar(
                    &self.graph,
                    NodeIndex::new(from),
                    |n| n.index() == to,
                    |e| e.weight().0,
                    |_| 0.0,
                )?;
                nodes.into_iter().map(|n| n.index()).collect()
            }
            Planner::Dfs => self.dfs(map, from, to)?,
        };
        let mut waypoints = vec![map.areas[from].goal];
        for w in path.windows(2) {
            let door = self
                .graph
                .edges_connecting(NodeIndex::new(w[0]), NodeIndex::new(w[1]))
                .min_by(|x, y| x.weight().0.total_cmp(&y.weight().0))
                .map(|e| map.doors[e.weight().1].point);
            if let Some(p) = door {
                waypoints.push(p);
            }
        }
        if from != to {
            waypoints.push(map.areas[to].goal);
        }
        let length = waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        Some(Plan {
            planner: planner.name().into(),
            from: map.areas[from].id.clone(),
            areas: path.iter().map(|&i| map.areas[i].id.clone()).collect(),
            waypoints: waypoints.iter().map(|p| [round(p.x), round(p.y)]).collect(),
            length: round(length),
        })
    }

    fn dfs(&self, map: &Map, from: usize, to: usize) -> Option<Vec<usize>> {
        let mut seen = vec![false; map.len()];
        let mut stack: Vec<(usize, Vec<usize>)> = vec![(from, Vec::new())];
        let mut path: Vec<usize> = Vec::new();
        // Explicit stack of (node, remaining neighbours) so deep maps cannot overflow.
        seen[from] = true;
        path.push(from);
        stack[0].1 = self.neighbours(map, from);
        while let Some((_, rest)) = stack.last_mut() {
            if path.last() == Some(&to) {
                return Some(path);
            }
            match rest.pop() {
                Some(n) if !seen[n] => {
                    seen[n] = true;
                    path.push(n);
                    let next = self.neighbours(map, n);
                    stack.push((n, next));
                }
                Some(_) => {}
                None => {
                    stack.pop();
                    path.pop();
                }
            }
        }
        None
    }

    /// Neighbours in reverse id order, so popping visits them in id order.
    fn neighbours(&self, map: &Map, n: usize) -> Vec<usize> {
        let mut v: Vec<usize> = self
            .graph
            .neighbors(NodeIndex::new(n))
            .map(|x| x.index())
            .collect();
        v.sort_by(|a, b| map.areas[*b].id.cmp(&map.areas[*a].id));
        v.dedup();
        v
    }
}

pub(crate) fn round(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}
