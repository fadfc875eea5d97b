//! A bounded, open-loop load generator for `beliefnav serve`, loopback only.
//!
//! `cargo run --release --example loadgen -- --addr 127.0.0.1:PORT [--pid SERVER_PID]
//!  [--rates 500,1000,2000,3000] [--secs 15] [--connections 32]`
//!
//! Each stage sends `rate` requests per second for `secs` seconds, on a fixed schedule that does
//! not wait for answers (so a slow server shows as latency, not as a lower offered rate), over
//! keep-alive HTTP/1.1 connections. Latency is measured from the moment a request was *due*,
//! so time spent queued behind a slow answer counts. Phrases cycle through a fixed office mix.
//! It prints one Markdown table row per stage: throughput, p50/p99/max, errors, and the
//! server's resident memory (from /proc/PID/status) before and after the stage.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use http_body_util::{BodyExt, Full};
use hyper::body::Bytes;
use hyper::Request;
use hyper_util::rt::TokioIo;
use tokio::sync::mpsc;

const PHRASES: [&str; 8] = [
    "the golden gate meeting room",
    "the meeting room near the north exit",
    "the meeting room to the north of the entertainment area",
    "the area between yosemite and hardware",
    "the meeting room across from the game room",
    "the phone room near the kitchen and south of zion",
    "the meeting room near the nort exit",
    "go to room 124",
];

struct Args {
    addr: SocketAddr,
    pid: Option<u32>,
    rates: Vec<u64>,
    secs: u64,
    connections: usize,
    /// Where to write `stage, due (ms from the stage's start), latency (ms), ok` per request.
    trace: Option<std::path::PathBuf>,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        addr: "127.0.0.1:8080".parse().expect("literal"),
        pid: None,
        rates: vec![500, 1000, 2000, 3000],
        secs: 15,
        connections: 32,
        trace: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(format!("`{flag}` needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("bad `{flag} {value}`: {e}");
        match flag.as_str() {
            "--addr" => a.addr = value.parse().map_err(|e| bad(&e))?,
            "--pid" => a.pid = Some(value.parse().map_err(|e| bad(&e))?),
            "--rates" => {
                a.rates = value
                    .split(',')
                    .map(|r| r.trim().parse())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(&e))?
            }
            "--secs" => a.secs = value.parse().map_err(|e| bad(&e))?,
            "--connections" => a.connections = value.parse().map_err(|e| bad(&e))?,
            "--trace" => a.trace = Some(value.into()),
            _ => return Err(format!("unknown flag `{flag}`")),
        }
    }
    // Load is only ever sent to this machine.
    if !a.addr.ip().is_loopback() {
        return Err(format!(
            "`{}` is not a loopback address: use 127.0.0.1",
            a.addr
        ));
    }
    if a.secs == 0 || a.secs > 120 || a.rates.iter().any(|&r| r == 0 || r > 20_000) {
        return Err("stages are 1..=120 s at 1..=20000 requests/s".into());
    }
    a.connections = a.connections.clamp(1, 256);
    Ok(a)
}

/// One finished request: when it was due, its latency from then, and whether it got a 200.
type Outcome = (Instant, Duration, bool);

/// A keep-alive connection working through the requests given to it, in order.
async fn connection(
    addr: SocketAddr,
    mut jobs: mpsc::UnboundedReceiver<(Instant, usize)>,
    done: mpsc::UnboundedSender<Outcome>,
) {
    let mut sender = None;
    while let Some((due, k)) = jobs.recv().await {
        if sender.is_none() {
            sender = connect(addr).await;
        }
        let ok = match sender.as_mut() {
            Some(s) => send(s, addr, k).await,
            None => false,
        };
        if !ok {
            // Reconnect on the next request rather than reuse a broken connection.
            sender = None;
        }
        let _ = done.send((due, due.elapsed(), ok));
    }
}

async fn connect(addr: SocketAddr) -> Option<hyper::client::conn::http1::SendRequest<Full<Bytes>>> {
    let tcp = tokio::net::TcpStream::connect(addr).await.ok()?;
    tcp.set_nodelay(true).ok()?;
    let (sender, conn) = hyper::client::conn::http1::handshake(TokioIo::new(tcp))
        .await
        .ok()?;
    tokio::spawn(conn);
    Some(sender)
}

async fn send(
    s: &mut hyper::client::conn::http1::SendRequest<Full<Bytes>>,
    addr: SocketAddr,
    k: usize,
) -> bool {
    let body = format!(r#"{{"text": "{}"}}"#, PHRASES[k % PHRASES.len()]);
    let Ok(req) = Request::post("/v1/ground")
        .header("host", addr.to_string())
        .header("content-type", "application/json")
        .body(Full::new(Bytes::from(body)))
    else {
        return false;
    };
    if s.ready().await.is_err() {
        return false;
    }
    match s.send_request(req).await {
        Ok(res) => {
            let ok = res.status() == 200;
            // Read the whole answer: the server's work includes writing it.
            ok & res.into_body().collect().await.is_ok()
        }
        Err(_) => false,
    }
}

fn rss_kib(pid: Option<u32>) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{}/status", pid?)).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn percentile(sorted: &[Duration], q: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let i = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[i]
}

#[tokio::main(flavor = "current_thread")]
async fn main() {
    let a = match args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("loadgen: {e}");
            std::process::exit(2);
        }
    };
    let (done_tx, mut done_rx) = mpsc::unbounded_channel();
    let lanes: Vec<_> = (0..a.connections)
        .map(|_| {
            let (tx, rx) = mpsc::unbounded_channel();
            tokio::spawn(connection(a.addr, rx, done_tx.clone()));
            tx
        })
        .collect();
    println!("| offered req/s | sent | answered req/s | p50 ms | p99 ms | max ms | errors | server RSS before → after |");
    println!("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |");
    let mut k = 0usize;
    let mut trace = String::new();
    for &rate in &a.rates {
        let rss0 = rss_kib(a.pid);
        let total = rate * a.secs;
        let start = Instant::now();
        let every = Duration::from_secs_f64(1.0 / rate as f64);
        let mut latencies = Vec::with_capacity(total as usize);
        let mut errors = 0u64;
        let mut sent = 0u64;
        // Issue on schedule; collect answers in between.
        while sent < total {
            let due = start + every.mul_f64(sent as f64);
            let now = Instant::now();
            if due > now {
                tokio::select! {
                    _ = tokio::time::sleep(due - now) => {}
                    Some((t, d, ok)) = done_rx.recv() => {
                        record(&mut trace, a.trace.is_some(), rate, t - start, d, ok);
                        if ok { latencies.push(d) } else { errors += 1 }
                        continue;
                    }
                }
            }
            let _ = lanes[k % lanes.len()].send((due, k));
            k += 1;
            sent += 1;
        }
        // Drain, but never wait more than 10 s past the stage.
        let deadline = start + Duration::from_secs(a.secs + 10);
        while (latencies.len() as u64 + errors) < total {
            match tokio::time::timeout_at(deadline.into(), done_rx.recv()).await {
                Ok(Some((t, d, ok))) => {
                    record(&mut trace, a.trace.is_some(), rate, t - start, d, ok);
                    if ok {
                        latencies.push(d)
                    } else {
                        errors += 1
                    }
                }
                _ => break,
            }
        }
        let lost = total - (latencies.len() as u64 + errors);
        let elapsed = start.elapsed().as_secs_f64();
        latencies.sort();
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let rss =
            |r: Option<u64>| r.map_or("?".into(), |r| format!("{:.1} MiB", r as f64 / 1024.0));
        println!(
            "| {rate} | {total} | {:.0} | {:.2} | {:.2} | {:.2} | {} | {} → {} |",
            latencies.len() as f64 / elapsed,
            ms(percentile(&latencies, 0.50)),
            ms(percentile(&latencies, 0.99)),
            ms(latencies.last().copied().unwrap_or_default()),
            errors + lost,
            rss(rss0),
            rss(rss_kib(a.pid)),
        );
    }
    if let Some(path) = &a.trace {
        if let Err(e) = std::fs::write(path, trace) {
            eprintln!("loadgen: cannot write `{}`: {e}", path.display());
        }
    }
}

fn record(out: &mut String, on: bool, rate: u64, due: Duration, latency: Duration, ok: bool) {
    if on {
        use std::fmt::Write;
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let _ = writeln!(
            out,
            "{rate} {:.3} {:.3} {}",
            ms(due),
            ms(latency),
            u8::from(ok)
        );
    }
}
