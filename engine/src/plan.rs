//! Area-level path planning over the door graph: the paper's depth-first search, and the
//! shortest path by walking distance (door to door, as plans are measured), the default.

use petgraph::graph::{NodeIndex, UnGraph};

use crate::map::geometry::P2;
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
    /// Area -> the doors (indexes into `map.doors`) it has.
    doors_of: Vec<Vec<usize>>,
    /// Area -> the smallest area index of its connected part of the door graph.
    part: Vec<usize>,
}

/// A door reached at some walking distance, for the heap of [`DoorGraph::walking`] (nearest
/// first; distances are finite, so `total_cmp` orders them).
#[derive(PartialEq)]
struct Reached(f64, usize);

impl Eq for Reached {}

impl PartialOrd for Reached {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Reached {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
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
        let mut doors_of = vec![Vec::new(); map.len()];
        for (k, d) in map.doors.iter().enumerate() {
            doors_of[d.a].push(k);
            if d.b != d.a {
                doors_of[d.b].push(k);
            }
        }
        let part = parts(map);
        DoorGraph {
            graph,
            doors_of,
            part,
        }
    }

    /// The areas area `a` has a door to.
    pub fn door_neighbours<'a>(
        &'a self,
        map: &'a Map,
        a: usize,
    ) -> impl Iterator<Item = usize> + 'a {
        let doors = &map.doors;
        self.doors_of[a].iter().map(move |&k| {
            if doors[k].a == a {
                doors[k].b
            } else {
                doors[k].a
            }
        })
    }

    /// Whether some door path joins areas `a` and `b`.
    pub fn joined(&self, a: usize, b: usize) -> bool {
        self.part[a] == self.part[b]
    }

    /// Walking distance from area `from` to each of `targets`, door to door: from `from`'s goal
    /// point to one of its doors, straight across each area passed from the door one entered by
    /// to the door one leaves by (plus each door's `cost`), to the target's goal point. Unlike
    /// [`DoorGraph::distances`] a walk along a corridor does not detour through the corridor's
    /// middle. Infinite for a target no door path reaches; 0 for `from` itself. The search
    /// stops once every target is settled.
    pub fn walking(&self, map: &Map, from: usize, targets: &[usize]) -> Vec<f64> {
        let mut best = vec![f64::INFINITY; targets.len()];
        let mut at = vec![f64::INFINITY; map.doors.len()];
        let mut heap = std::collections::BinaryHeap::new();
        let start = map.areas[from].goal;
        for &k in &self.doors_of[from] {
            let d = (map.doors[k].point - start).norm() + map.doors[k].cost;
            if d < at[k] {
                at[k] = d;
                heap.push(Reached(d, k));
            }
        }
        for (t, &j) in targets.iter().enumerate() {
            if j == from {
                best[t] = 0.0;
            }
        }
        while let Some(Reached(d, k)) = heap.pop() {
            if d > at[k] {
                continue;
            }
            // Every target already has a walk no longer than any still to be found.
            if best.iter().all(|&b| b <= d) {
                break;
            }
            let door = &map.doors[k];
            for (t, &j) in targets.iter().enumerate() {
                if j == door.a || j == door.b {
                    best[t] = best[t].min(d + (map.areas[j].goal - door.point).norm());
                }
            }
            for area in [door.a, door.b] {
                for &m in &self.doors_of[area] {
                    let next = &map.doors[m];
                    let nd = d + (next.point - door.point).norm() + next.cost;
                    if nd < at[m] {
                        at[m] = nd;
                        heap.push(Reached(nd, m));
                    }
                }
            }
        }
        best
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
        let (path, mut waypoints) = match planner {
            Planner::Shortest => self.shortest(map, from, to)?,
            Planner::Dfs => {
                let path = self.dfs(map, from, to)?;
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
                (path, waypoints)
            }
        };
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

    /// The shortest walk from `from`'s goal point to `to`'s, measured as the plan's length is
    /// (straight lines door to door, plus each door's `cost`): Dijkstra over (door, area
    /// entered) states. A search over areas with centre-door-centre weights is not the same:
    /// it charges every corridor passed a detour through its middle, and so prefers routes
    /// through few large areas over shorter ones through many. Returns the areas passed and
    /// the waypoints up to the last door (the caller adds `to`'s goal point).
    fn shortest(&self, map: &Map, from: usize, to: usize) -> Option<(Vec<usize>, Vec<P2>)> {
        let start = map.areas[from].goal;
        if from == to {
            return Some((vec![from], vec![start]));
        }
        let other = |k: usize, area: usize| {
            let d = &map.doors[k];
            if d.a == area {
                d.b
            } else {
                d.a
            }
        };
        // State `s` = door `s / 2` passed into its area `a` (`s % 2 == 0`) or `b`.
        let state = |k: usize, into: usize| 2 * k + usize::from(into != map.doors[k].a);
        let entered = |s: usize| {
            let d = &map.doors[s / 2];
            if s.is_multiple_of(2) {
                d.a
            } else {
                d.b
            }
        };
        let mut dist = vec![f64::INFINITY; 2 * map.doors.len()];
        let mut prev = vec![usize::MAX; 2 * map.doors.len()];
        let mut heap = std::collections::BinaryHeap::new();
        for &k in &self.doors_of[from] {
            let s = state(k, other(k, from));
            let d = (map.doors[k].point - start).norm() + map.doors[k].cost;
            if d < dist[s] {
                dist[s] = d;
                heap.push(Reached(d, s));
            }
        }
        let goal = map.areas[to].goal;
        let mut best: Option<(f64, usize)> = None;
        while let Some(Reached(d, s)) = heap.pop() {
            if d > dist[s] {
                continue;
            }
            if best.is_some_and(|(b, _)| b <= d) {
                break;
            }
            let (k, area) = (s / 2, entered(s));
            let p = map.doors[k].point;
            if area == to {
                let total = d + (goal - p).norm();
                if best.is_none_or(|(b, _)| total < b) {
                    best = Some((total, s));
                }
                continue;
            }
            for &m in &self.doors_of[area] {
                if m == k {
                    continue;
                }
                let next = state(m, other(m, area));
                let nd = d + (map.doors[m].point - p).norm() + map.doors[m].cost;
                if nd < dist[next] {
                    dist[next] = nd;
                    prev[next] = s;
                    heap.push(Reached(nd, next));
                }
            }
        }
        let (_, mut s) = best?;
        let mut states = vec![s];
        while prev[s] != usize::MAX {
            s = prev[s];
            states.push(s);
        }
        states.reverse();
        let mut path = vec![from];
        let mut waypoints = vec![start];
        for s in states {
            path.push(entered(s));
            waypoints.push(map.doors[s / 2].point);
        }
        Some((path, waypoints))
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

/// Connected parts of the door graph by union-find: each area's part is named by its
/// smallest member.
fn parts(map: &Map) -> Vec<usize> {
    let mut up: Vec<usize> = (0..map.len()).collect();
    fn root(up: &mut [usize], mut x: usize) -> usize {
        while up[x] != x {
            up[x] = up[up[x]];
            x = up[x];
        }
        x
    }
    for d in &map.doors {
        let (a, b) = (root(&mut up, d.a), root(&mut up, d.b));
        if a != b {
            up[a.max(b)] = a.min(b);
        }
    }
    (0..map.len()).map(|i| root(&mut up, i)).collect()
}

pub(crate) fn round(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}
