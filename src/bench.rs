//! `beliefnav bench`: ground a JSONL query set and report Top-1/Top-5 by number of steps.

use std::collections::BTreeMap;
use std::path::Path;

use beliefnav_engine::Engine;
use miette::{miette, IntoDiagnostic, Result};
use serde::Deserialize;
use serde_json::json;

use crate::cli::Format;

#[derive(Deserialize)]
struct Query {
    qid: serde_json::Value,
    text: String,
    #[serde(default)]
    target: Option<String>,
    #[serde(default)]
    from: Option<String>,
}

#[derive(Default)]
struct Tally {
    n: usize,
    top1: usize,
    top5: usize,
    /// Answered `ok`, and of those, right at Top-1.
    answered: usize,
    answered_right: usize,
}

impl Tally {
    /// The figures of one group, as percentages: coverage is the share answered `ok`,
    /// `ok_accuracy` the share of those that are right, `confident_wrong` the share of all
    /// queries answered `ok` and wrong: the figure that matters most for a robot.
    fn json(&self) -> serde_json::Value {
        json!({
            "queries": self.n,
            "top1": pct(self.top1, self.n),
            "top5": pct(self.top5, self.n),
            "coverage": pct(self.answered, self.n),
            "ok_accuracy": pct(self.answered_right, self.answered),
            "confident_wrong": pct(self.answered - self.answered_right, self.n),
        })
    }

    fn row(&self, name: &str) -> String {
        format!(
            "{:<8} {:>9} {:>8.2} {:>8.2} {:>10.2} {:>8.2} {:>10.2}",
            name,
            self.n,
            pct(self.top1, self.n),
            pct(self.top5, self.n),
            pct(self.answered, self.n),
            pct(self.answered_right, self.answered),
            pct(self.answered - self.answered_right, self.n)
        )
    }
}

fn pct(a: usize, n: usize) -> f64 {
    if n == 0 {
        0.0
    } else {
        100.0 * a as f64 / n as f64
    }
}

/// Bounds on the query file.
pub struct Limits {
    pub max_file_bytes: u64,
    pub max_line_bytes: usize,
}

/// An error about line `no` (1-based) of the query file.
fn at_line(path: &Path, no: usize, message: impl std::fmt::Display, help: &str) -> miette::Report {
    miette!(
        code = "beliefnav::bench::query",
        help = help.to_string(),
        "{}:{no}: {message}",
        path.display()
    )
}

/// The query file's lines: no directory, bounded size and line length, UTF-8 (a leading BOM
/// is dropped), each error naming `file:line`.
fn read_lines(path: &Path, limits: &Limits) -> Result<Vec<String>> {
    if path.is_dir() {
        return Err(miette!(
            code = "beliefnav::bench::io",
            help = "the last argument of `bench` is a JSONL query file",
            "`{}` is a folder, not a query file",
            path.display()
        ));
    }
    beliefnav_engine::limits::check_file(
        path,
        limits.max_file_bytes,
        "query file",
        "`--max-file-bytes`",
    )?;
    let bytes =
        beliefnav_engine::limits::read_regular(path, limits.max_file_bytes).map_err(|e| {
            miette!(
                code = "beliefnav::bench::io",
                help = "the last argument of `bench` is a JSONL query file",
                "cannot read `{}`: {e}",
                path.display()
            )
        })?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let mut lines = Vec::new();
    for (k, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        if raw.len() > limits.max_line_bytes {
            let message = format!(
                "the line is {} bytes long; at most {} are accepted",
                raw.len(),
                limits.max_line_bytes
            );
            return Err(at_line(
                path,
                k + 1,
                message,
                "one query per line; raise `--max-line-bytes` for longer lines",
            ));
        }
        let line = std::str::from_utf8(raw).map_err(|e| {
            let message = format!(
                "not UTF-8 text (bad byte at column {})",
                e.valid_up_to() + 1
            );
            at_line(path, k + 1, message, "save the query file as UTF-8")
        })?;
        lines.push(line.to_string());
    }
    Ok(lines)
}

/// Adds to a query's line its phrase-level kind matches, each with every kind it was ranked
/// among, and the kind of its target (`--phrase-readings`).
fn add_readings(
    line: &mut serde_json::Value,
    engine: &Engine,
    read: &[beliefnav_engine::result::PhraseReading],
    target: Option<&str>,
) {
    let read: Vec<_> = read
        .iter()
        .map(|r| {
            json!({"text": r.text, "span": r.span, "destination": r.destination,
                   "decided": r.decided, "sure": r.sure, "ranked": r.ranked})
        })
        .collect();
    line["readings"] = json!(read);
    line["target_kind"] = json!(target.and_then(|t| kind_of(engine, t)));
}

/// The kind of place (phrase-level matching's label) of area `id`.
fn kind_of(engine: &Engine, id: &str) -> Option<String> {
    let i = engine.map.index_of(id)?;
    engine
        .kinds
        .kinds
        .iter()
        .find(|k| k.areas.contains(&i))
        .map(|k| k.label.clone())
}

/// Reads the query on line `no`, checking that its `target` and `from` are areas of the map.
fn query(engine: &Engine, path: &Path, no: usize, line: &str) -> Result<Query> {
    let q: Query = serde_json::from_str(line).map_err(|e| {
        let help = r#"each line is {"qid": ..., "text": "...", "target": "optional area id", "from": "optional area id"}"#;
        at_line(path, no, format_args!("column {}: {e}", e.column()), help)
    })?;
    for (field, id) in [("target", &q.target), ("from", &q.from)] {
        if let Some(id) = id {
            if let Err(e) = engine.map.require(id, field) {
                let help = miette::Diagnostic::help(&e).map_or(String::new(), |h| h.to_string());
                let message = format!(
                    "`{field}` names `{id}`, which is not an area of map `{}`",
                    engine.map.name
                );
                return Err(at_line(path, no, message, &help));
            }
        }
    }
    Ok(q)
}

pub fn run(
    engine: &Engine,
    path: &Path,
    format: Format,
    timing: bool,
    readings: bool,
    limits: &Limits,
) -> Result<()> {
    let lines = read_lines(path, limits)?;
    let bar = indicatif::ProgressBar::new(lines.len() as u64);
    bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    let started = std::time::Instant::now();
    let mut by_steps: BTreeMap<usize, Tally> = BTreeMap::new();
    let mut all = Tally::default();
    // Answers by status name ("ok", "ambiguous", "no_match", ...), and phrases that did not parse.
    let mut statuses: BTreeMap<String, usize> = BTreeMap::new();
    let mut errors = 0;
    let (mut cold, mut texts): (Vec<f64>, Vec<String>) = (Vec::new(), Vec::new());
    for (no, line) in lines.iter().enumerate() {
        if started.elapsed().as_secs_f64() < 1.0 {
            bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
        } else if bar.is_hidden() {
            bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
        bar.inc(1);
        if line.trim().is_empty() {
            continue;
        }
        let q = query(engine, path, no + 1, line)?;
        let t0 = std::time::Instant::now();
        let mut asked = beliefnav_engine::Query::new(&q.text).from_opt(q.from.as_deref());
        if q.from.is_some() {
            asked = asked.plan(Default::default());
        }
        let grounded = engine.ground(asked);
        cold.push(t0.elapsed().as_secs_f64());
        texts.push(q.text.clone());
        // `None`: the phrase did not parse (counted apart from the answers).
        let (status, top, steps, error, read) = match grounded {
            Ok(g) => {
                let name = serde_json::to_value(g.status).into_diagnostic()?;
                let name = name.as_str().unwrap_or("unknown").to_string();
                *statuses.entry(name.clone()).or_default() += 1;
                (name, g.top, g.steps, None, g.readings)
            }
            Err(e) => {
                errors += 1;
                let message = beliefnav_engine::limits::clip(&e.to_string(), 200).into_owned();
                let parse_error = "parse_error".to_string();
                (parse_error, Vec::new(), 0, Some(message), Vec::new())
            }
        };
        let hit1 = q
            .target
            .as_ref()
            .is_some_and(|t| top.first().is_some_and(|r| &r.id == t));
        let hit5 = q
            .target
            .as_ref()
            .is_some_and(|t| top.iter().take(5).any(|r| &r.id == t));
        if q.target.is_some() {
            for t in [by_steps.entry(steps).or_default(), &mut all] {
                t.n += 1;
                t.top1 += hit1 as usize;
                t.top5 += hit5 as usize;
                if status == "ok" {
                    t.answered += 1;
                    t.answered_right += hit1 as usize;
                }
            }
        }
        if format == Format::Json {
            let top: Vec<_> = top
                .iter()
                .take(5)
                .map(|r| json!({"id": r.id, "p": r.p}))
                .collect();
            let mut line = json!({"qid": q.qid, "status": status, "top": top, "steps": steps});
            if let Some(e) = error {
                line["error"] = json!(e);
            }
            if readings {
                add_readings(&mut line, engine, &read, q.target.as_deref());
            }
            outln!("{line}");
        }
    }
    let count = |name: &str| statuses.get(name).copied().unwrap_or(0);
    let (ambiguous, no_match, partial) = (count("ambiguous"), count("no_match"), count("partial"));
    bar.finish_and_clear();
    let timings = timing.then(|| {
        // Warm: the same queries again, several rounds, after every cache has been filled.
        let mut warm = Vec::new();
        let round = std::time::Instant::now();
        for _ in 0..20 {
            for t in &texts {
                let t0 = std::time::Instant::now();
                let _ = engine.ground(t);
                warm.push(t0.elapsed().as_secs_f64());
            }
            if round.elapsed().as_secs_f64() > 2.0 {
                break;
            }
        }
        (Latency::of(cold.clone()), Latency::of(warm))
    });
    match format {
        Format::Json => {
            let groups: BTreeMap<String, _> = by_steps
                .iter()
                .map(|(k, t)| (k.to_string(), t.json()))
                .collect();
            let mut summary = all.json();
            let extra = json!({"timing": timings.as_ref().map(|(c, w)| json!({"cold": c, "warm": w})), "ambiguous": ambiguous, "no_match": no_match, "partial": partial, "statuses": statuses, "parse_errors": errors, "by_steps": groups, "matcher": engine.matcher.name()});
            if let (Some(s), serde_json::Value::Object(e)) = (summary.as_object_mut(), extra) {
                s.extend(e);
            }
            outln!("{}", json!({ "summary": summary }));
        }
        Format::Text => {
            outln!(
                "{:<8} {:>9} {:>8} {:>8} {:>10} {:>8} {:>10}",
                "# Steps",
                "# Queries",
                "Top1 %",
                "Top5 %",
                "Coverage %",
                "OkAcc %",
                "ConfWrong %"
            );
            outln!("{}", all.row("Any"));
            for (k, t) in &by_steps {
                outln!("{}", t.row(&k.to_string()));
            }
            outln!("ambiguous: {ambiguous}   partial: {partial}   no match: {no_match}   parse errors: {errors}   matcher: {}", engine.matcher.name());
            if let Some((c, w)) = &timings {
                for (name, l) in [("cold", c), ("warm", w)] {
                    outln!(
                        "{name}: p50 {:.3} ms   p99 {:.3} ms   {:.0} queries/s   ({} runs)",
                        l.p50_ms,
                        l.p99_ms,
                        l.per_second,
                        l.runs
                    );
                }
            }
        }
    }
    Ok(())
}

/// `beliefnav bench synth`: the paper's single-update set, next to the paper's figures.
pub fn synth(engine: &Engine, k: usize, seed: u64, format: Format) -> Result<()> {
    let report = beliefnav_engine::synth::run(engine, k, seed);
    let total = report.total();
    if format == Format::Json {
        outln!("{}", serde_json::to_string(&json!({"summary": {"samples": total.samples, "type_accuracy": pct(total.type_correct, total.samples), "direction_within_pi_8": pct(total.direction_within_pi_8, total.direction_samples), "precise_area_accuracy": pct(total.area_correct, total.area_samples), "skipped": report.skipped, "by_type": report.by_type, "failures": report.failures}})).into_diagnostic()?);
        return Ok(());
    }
    outln!(
        "{:<12} {:>8} {:>9} {:>12} {:>10}",
        "type",
        "samples",
        "type %",
        "dir<=pi/8 %",
        "area %"
    );
    for (t, s) in &report.by_type {
        let dir = if s.direction_samples > 0 {
            format!("{:.2}", pct(s.direction_within_pi_8, s.direction_samples))
        } else {
            "-".into()
        };
        let area = if s.area_samples > 0 {
            format!("{:.2}", pct(s.area_correct, s.area_samples))
        } else {
            "-".into()
        };
        outln!(
            "{:<12} {:>8} {:>9.2} {:>12} {:>10}",
            t,
            s.samples,
            pct(s.type_correct, s.samples),
            dir,
            area
        );
    }
    outln!(
        "{:<12} {:>8} {:>9.2} {:>12.2} {:>10.2}",
        "all",
        total.samples,
        pct(total.type_correct, total.samples),
        pct(total.direction_within_pi_8, total.direction_samples),
        pct(total.area_correct, total.area_samples)
    );
    outln!(
        "precise samples skipped (no template singles out the top area): {}",
        report.skipped
    );
    outln!("paper (learned, Sec. IV-B): precise-area accuracy about 90 %");
    for f in report.failures.iter().take(10) {
        outln!("  miss: {f}");
    }
    Ok(())
}

/// Per-query latency over a set of runs.
#[derive(serde::Serialize)]
struct Latency {
    runs: usize,
    p50_ms: f64,
    p99_ms: f64,
    per_second: f64,
}

impl Latency {
    fn of(mut secs: Vec<f64>) -> Latency {
        secs.sort_by(f64::total_cmp);
        let at = |q: f64| {
            secs.get(((secs.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
                * 1e3
        };
        let total: f64 = secs.iter().sum();
        Latency {
            runs: secs.len(),
            p50_ms: at(0.5),
            p99_ms: at(0.99),
            per_second: if total > 0.0 {
                secs.len() as f64 / total
            } else {
                0.0
            },
        }
    }
}
