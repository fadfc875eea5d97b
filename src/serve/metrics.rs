//! Request metrics in the Prometheus text format (`GET /metrics`): counts by route, method and
//! status, and a latency histogram by route. Hand-written because it is a few counters; a
//! metrics crate would bring a registry and a recorder for the same output.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::middleware::Next;
use axum::response::Response;

/// Upper bounds of the latency buckets, seconds: grounding takes 0.1–3 ms on an office map.
const BUCKETS: [f64; 12] = [
    0.0005, 0.001, 0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5,
];

#[derive(Default)]
struct Histogram {
    counts: [u64; BUCKETS.len()],
    sum: f64,
    n: u64,
}

#[derive(Default)]
struct Inner {
    requests: BTreeMap<(String, String, u16), u64>,
    latency: BTreeMap<String, Histogram>,
}

/// Shared by the middleware and the `/metrics` handler.
#[derive(Clone, Default)]
pub struct Metrics(Arc<Mutex<Inner>>);

impl Metrics {
    fn observe(&self, route: String, method: String, status: u16, seconds: f64) {
        let mut m = self.0.lock().unwrap_or_else(|p| p.into_inner());
        *m.requests
            .entry((route.clone(), method, status))
            .or_default() += 1;
        let h = m.latency.entry(route).or_default();
        // Cumulative buckets are summed at render time; here each observation lands in one.
        if let Some(k) = BUCKETS.iter().position(|&b| seconds <= b) {
            h.counts[k] += 1;
        }
        h.sum += seconds;
        h.n += 1;
    }

    /// The Prometheus exposition text; `extra` is appended as is (engine gauges).
    pub fn render(&self, extra: &str) -> String {
        let m = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let mut s = String::new();
        s.push_str(
            "# HELP beliefnav_http_requests_total HTTP requests by route, method and status.\n",
        );
        s.push_str("# TYPE beliefnav_http_requests_total counter\n");
        for ((route, method, status), n) in &m.requests {
            let _ = writeln!(
                s,
                "beliefnav_http_requests_total{{route=\"{route}\",method=\"{method}\",status=\"{status}\"}} {n}"
            );
        }
        s.push_str("# HELP beliefnav_http_request_duration_seconds Time to answer, by route.\n");
        s.push_str("# TYPE beliefnav_http_request_duration_seconds histogram\n");
        for (route, h) in &m.latency {
            let mut acc = 0;
            for (b, c) in BUCKETS.iter().zip(h.counts) {
                acc += c;
                let _ = writeln!(
                    s,
                    "beliefnav_http_request_duration_seconds_bucket{{route=\"{route}\",le=\"{b}\"}} {acc}"
                );
            }
            let _ = writeln!(
                s,
                "beliefnav_http_request_duration_seconds_bucket{{route=\"{route}\",le=\"+Inf\"}} {}",
                h.n
            );
            let _ = writeln!(
                s,
                "beliefnav_http_request_duration_seconds_sum{{route=\"{route}\"}} {}",
                h.sum
            );
            let _ = writeln!(
                s,
                "beliefnav_http_request_duration_seconds_count{{route=\"{route}\"}} {}",
                h.n
            );
        }
        s.push_str(extra);
        s
    }
}

/// Middleware: times every request and counts it under its route pattern (unknown paths all
/// count as `other`, so scanning for URLs cannot grow the label set without bound).
pub async fn record(State(metrics): State<Metrics>, req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "other".to_string(), |p| p.as_str().to_string());
    let method = req.method().as_str().to_string();
    let start = Instant::now();
    let res = next.run(req).await;
    metrics.observe(
        route,
        method,
        res.status().as_u16(),
        start.elapsed().as_secs_f64(),
    );
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_are_cumulative_and_counted_by_status() {
        let m = Metrics::default();
        m.observe("/v1/ground".into(), "POST".into(), 200, 0.0007);
        m.observe("/v1/ground".into(), "POST".into(), 200, 0.03);
        m.observe("/v1/ground".into(), "POST".into(), 422, 0.0001);
        let text = m.render("");
        assert!(text.contains(
            "beliefnav_http_requests_total{route=\"/v1/ground\",method=\"POST\",status=\"200\"} 2"
        ));
        assert!(text.contains("status=\"422\"} 1"));
        assert!(
            text.contains("route=\"/v1/ground\",le=\"0.0005\"} 1"),
            "{text}"
        );
        assert!(
            text.contains("route=\"/v1/ground\",le=\"0.001\"} 2"),
            "{text}"
        );
        assert!(
            text.contains("route=\"/v1/ground\",le=\"0.05\"} 3"),
            "{text}"
        );
        assert!(text.contains("duration_seconds_count{route=\"/v1/ground\"} 3"));
    }
}
