//! A `beliefnav serve` process on 127.0.0.1 with an ephemeral port, for the tests, and a
//! small HTTP client on top of ureq that hands back the status and the body of any answer.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde_json::Value;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

pub struct Server {
    pub child: Child,
    pub base: String,
    /// Everything the server logged so far.
    pub log: Arc<Mutex<String>>,
}

impl Server {
    /// Starts `beliefnav serve --addr 127.0.0.1:0 --embedder lexical ARGS` from the repository
    /// root and waits for the port it printed.
    pub fn start(args: &[&str]) -> Server {
        Server::start_in(Path::new(ROOT), args)
    }

    pub fn start_in(dir: &Path, args: &[&str]) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_beliefnav"))
            .env("BELIEFNAV_EMBEDDER", "lexical")
            .current_dir(dir)
            .args(["serve", "--addr", "127.0.0.1:0", "--embedder", "lexical"])
            .args(args)
            .env_remove("RUST_LOG")
            .env("NO_COLOR", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("beliefnav serve starts");
        let log = Arc::new(Mutex::new(String::new()));
        let stderr = child.stderr.take().expect("piped stderr");
        let sink = log.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                let mut l = sink.lock().expect("log lock");
                l.push_str(&line);
                l.push('\n');
            }
        });
        let mut first = String::new();
        BufReader::new(child.stdout.take().expect("piped stdout"))
            .read_line(&mut first)
            .expect("reads the first line");
        let Some(base) = first.trim().strip_prefix("listening on ") else {
            let _ = child.wait();
            std::thread::sleep(Duration::from_millis(100));
            panic!(
                "the server did not start: {first:?}\n{}",
                log.lock().expect("log lock")
            );
        };
        Server {
            base: base.to_string(),
            child,
            log,
        }
    }

    pub fn log(&self) -> String {
        self.log.lock().expect("log lock").clone()
    }

    /// Status and body of `POST path` with a raw body.
    pub fn post_raw(&self, path: &str, body: &str) -> (u16, String) {
        answer(
            agent()
                .post(&format!("{}{path}", self.base))
                .header("content-type", "application/json")
                .send(body),
        )
    }

    /// Status and JSON of `POST path`.
    pub fn post(&self, path: &str, body: &Value) -> (u16, Value) {
        let (status, text) = self.post_raw(path, &body.to_string());
        (status, json(&text))
    }

    /// Status, content type and body of `GET path`.
    pub fn get_raw(&self, path: &str) -> (u16, String, String) {
        let res = agent().get(&format!("{}{path}", self.base)).call();
        let kind = res
            .as_ref()
            .ok()
            .and_then(|r| r.headers().get("content-type"))
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let (s, b) = answer(res);
        (s, kind, b)
    }

    pub fn get(&self, path: &str) -> (u16, Value) {
        let (s, _, b) = self.get_raw(path);
        (s, json(&b))
    }

    /// Waits until `/v1/health` satisfies `ok`, at most 10 s.
    pub fn wait_health(&self, what: &str, ok: impl Fn(&Value) -> bool) -> Value {
        let start = Instant::now();
        loop {
            let (_, h) = self.get("/v1/health");
            if ok(&h) {
                return h;
            }
            assert!(
                start.elapsed() < Duration::from_secs(10),
                "health never showed {what}: {h}\n{}",
                self.log()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An agent that returns 4xx/5xx answers as answers rather than errors.
fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(30)))
        .build()
        .into()
}

fn answer(res: Result<ureq::http::Response<ureq::Body>, ureq::Error>) -> (u16, String) {
    let mut res = res.expect("the server answers");
    let status = res.status().as_u16();
    let body = res
        .body_mut()
        .with_config()
        .limit(64 * 1024 * 1024)
        .read_to_string()
        .expect("a text body");
    (status, body)
}

pub fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}
