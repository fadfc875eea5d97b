//! The page at `GET /` in a real headless Chromium, driven over WebDriver (chromedriver): type a
//! phrase, wait for the answer, check the goal and the question shown, keep screenshots in
//! `target/tmp/browser/`. Skipped, loudly, when Chromium or chromedriver is not installed
//! (`scripts/browser-test.sh` installs them from Debian's packages and runs this test), except
//! in CI (`CI=true`), where a missing browser fails the test.

use crate::server;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine as _;
use serde_json::{json, Value};
use server::Server;

const FLAGS: [&str; 8] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--window-size=1400,1100",
];

/// Whether this runs in CI (`CI` set to anything but empty, `0` or `false`, as CI services do).
fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

fn installed(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names
        .iter()
        .flat_map(|n| std::env::split_paths(&path).map(move |d| d.join(n)))
        .find(|p| p.is_file())
}

/// A chromedriver on a free loopback port, and one browser session in it.
struct Browser {
    driver: Child,
    base: String,
    session: String,
}

impl Browser {
    fn start(driver: &Path, chromium: &Path) -> Browser {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .expect("a free port")
            .port();
        let driver = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let base = format!("http://127.0.0.1:{port}");
        let mut b = Browser {
            driver,
            base,
            session: String::new(),
        };
        let start = Instant::now();
        while call("GET", &format!("{}/status", b.base), None).is_none() {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "chromedriver did not come up"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": FLAGS},
        }}});
        let v = b.post("/session", caps);
        b.session = v["value"]["sessionId"]
            .as_str()
            .expect("a session id")
            .to_string();
        b
    }

    fn post(&self, path: &str, body: Value) -> Value {
        let url = format!("{}{path}", self.base);
        let v = call("POST", &url, Some(body)).expect("chromedriver answers");
        assert!(v["value"].get("error").is_none(), "{path}: {v}");
        v
    }

    fn cmd(&self, path: &str, body: Value) -> Value {
        self.post(&format!("/session/{}{path}", self.session), body)["value"].clone()
    }

    fn js(&self, script: &str) -> Value {
        self.cmd("/execute/sync", json!({"script": script, "args": []}))
    }

    fn element(&self, css: &str) -> String {
        let v = self.cmd("/element", json!({"using": "css selector", "value": css}));
        // The W3C element reference is the only value of the returned object.
        let id = v
            .as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str);
        id.expect("an element reference").to_string()
    }

    fn wait_for(&self, what: &str, script: &str) {
        let start = Instant::now();
        while self.js(script) != json!(true) {
            let err = self.js("return document.getElementById('error').textContent");
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "page never showed {what}; error box: {err}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Types `phrase` into the text box, submits, and waits for answer number `n`.
    fn ask(&self, phrase: &str, n: usize) {
        let input = self.element("#phrase");
        self.cmd(&format!("/element/{input}/clear"), json!({}));
        self.cmd(&format!("/element/{input}/value"), json!({"text": phrase}));
        let go = self.element("#go");
        self.cmd(&format!("/element/{go}/click"), json!({}));
        self.wait_for(
            "the answer",
            &format!("return document.body.dataset.answered === '{n}'"),
        );
    }

    fn text(&self, id: &str) -> String {
        let v = self.js(&format!(
            "return document.getElementById('{id}').textContent"
        ));
        v.as_str().unwrap_or_default().to_string()
    }

    fn screenshot(&self, name: &str) -> PathBuf {
        let v = self.cmd_get("/screenshot");
        let png = base64::engine::general_purpose::STANDARD
            .decode(v.as_str().expect("base64 text"))
            .expect("a PNG");
        assert!(png.starts_with(b"\x89PNG"), "not a PNG");
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser");
        std::fs::create_dir_all(&dir).expect("screenshot folder");
        let path = dir.join(name);
        std::fs::write(&path, png).expect("write screenshot");
        path
    }

    fn cmd_get(&self, path: &str) -> Value {
        let url = format!("{}/session/{}{path}", self.base, self.session);
        call("GET", &url, None).expect("chromedriver answers")["value"].clone()
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = call(
                "DELETE",
                &format!("{}/session/{}", self.base, self.session),
                None,
            );
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn call(method: &str, url: &str, body: Option<Value>) -> Option<Value> {
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(60)))
        .build()
        .into();
    let res = match (method, body) {
        ("POST", Some(b)) => agent
            .post(url)
            .header("content-type", "application/json")
            .send(b.to_string()),
        ("DELETE", _) => agent.delete(url).call(),
        _ => agent.get(url).call(),
    };
    let text = res
        .ok()?
        .body_mut()
        .with_config()
        .limit(64 << 20)
        .read_to_string()
        .ok()?;
    serde_json::from_str(&text).ok()
}

/// Chromium and chromedriver, or `None` (after saying so loudly) when they are missing outside
/// CI; in CI a missing browser fails the test.
fn browser_or_skip() -> Option<(PathBuf, PathBuf)> {
    let (Some(chromium), Some(driver)) = (
        installed(&["chromium", "chromium-browser", "google-chrome"]),
        installed(&["chromedriver"]),
    ) else {
        // In CI a missing browser is a broken setup, not a pass: .ci/run installs both.
        assert!(
            !in_ci(),
            "chromium and/or chromedriver are not installed, and CI is set: the browser test must run in CI (.ci/run installs them)"
        );
        eprintln!(
            "\n*** SKIPPED the browser test: chromium and/or chromedriver are not installed.\n\
             *** Run scripts/browser-test.sh (apt-get install chromium chromium-driver) to run it.\n"
        );
        return None;
    };
    Some((chromium, driver))
}

#[test]
fn a_person_types_a_phrase_and_sees_the_goal() {
    let Some((chromium, driver)) = browser_or_skip() else {
        return;
    };
    let s = Server::start(&["--rules", "rules/default.ron", "--map", "maps/office.ron"]);
    let b = Browser::start(&driver, &chromium);
    b.cmd("/url", json!({"url": s.base}));
    b.wait_for("the map", "return document.body.dataset.ready === '1'");
    let areas = b.js("return document.querySelectorAll('#map path').length");
    assert_eq!(areas, json!(84), "every area of office.ron is drawn");

    b.ask("the meeting room near the north exit", 1);
    assert_eq!(b.text("status"), "ok");
    assert_eq!(b.text("goal"), "meeting room yosemite (124)");
    assert!(
        b.text("pose").starts_with("map x=45 y=45 yaw="),
        "{}",
        b.text("pose")
    );
    assert!(b.text("plan").starts_with("lobby → "), "{}", b.text("plan"));
    assert!(b.text("plan").contains("→ 124 ("), "{}", b.text("plan"));
    let marked = b.js("return !!document.getElementById('goal-marker')");
    assert_eq!(marked, json!(true), "the goal is marked on the map");
    let steps = b.js("return document.querySelectorAll('#steps .step').length");
    assert!(
        steps.as_u64().unwrap_or(0) >= 2,
        "one heatmap per step: {steps}"
    );
    let shot = b.screenshot("office-near-north-exit.png");
    eprintln!("screenshot: {}", shot.display());

    // Phone rooms 252 and 255 are both set into the game room.
    b.ask("the phone room in the game room", 2);
    assert_eq!(b.text("status"), "ambiguous");
    assert!(
        b.text("question").starts_with("did you mean"),
        "{}",
        b.text("question")
    );
    let shown = b.js("return !document.getElementById('question').hidden");
    assert_eq!(shown, json!(true));
    eprintln!(
        "screenshot: {}",
        b.screenshot("office-ambiguous.png").display()
    );

    b.ask(", ,", 3);
    assert!(
        b.text("error").contains("the destination phrase is empty"),
        "{}",
        b.text("error")
    );
}

#[test]
fn a_failed_phrase_clears_the_answer_and_every_status_has_a_badge() {
    let Some((chromium, driver)) = browser_or_skip() else {
        return;
    };
    let s = Server::start(&["--rules", "rules/default.ron", "--map", "maps/office.ron"]);
    let b = Browser::start(&driver, &chromium);
    b.cmd("/url", json!({"url": s.base}));
    b.wait_for("the map", "return document.body.dataset.ready === '1'");
    // Single-level map: no level selector.
    assert_eq!(
        b.js("return document.getElementById('level-box').hidden"),
        json!(true)
    );

    b.ask("the kitchen with the blue chairs", 1);
    assert_eq!(b.text("status"), "partial");
    // The badge is visible: a background that is not white (nor transparent) under white text.
    let bg = b.js("return getComputedStyle(document.getElementById('status')).backgroundColor");
    let bg = bg.as_str().unwrap_or_default().to_string();
    assert!(
        !["rgba(0, 0, 0, 0)", "rgb(255, 255, 255)", "transparent", ""].contains(&bg.as_str()),
        "partial badge background {bg}"
    );
    assert_eq!(
        b.js("return !!document.getElementById('goal-marker')"),
        json!(true)
    );

    b.ask(", ,", 2);
    assert!(
        b.text("error").contains("the destination phrase is empty"),
        "{}",
        b.text("error")
    );
    let left = b.js(
        "return [document.getElementById('answer').hidden, !!document.getElementById('goal-marker'), \
         document.getElementById('steps').children.length, \
         [...document.querySelectorAll('#map path')].filter(p => p.getAttribute('fill') !== '#fafafa').length]",
    );
    assert_eq!(
        left,
        json!([true, false, 0, 0]),
        "nothing of the last answer stays: {left}"
    );
    eprintln!(
        "screenshot: {}",
        b.screenshot("office-after-error.png").display()
    );
}

#[test]
fn imdf_labels_are_names_that_do_not_collide_and_levels_can_be_picked() {
    let Some((chromium, driver)) = browser_or_skip() else {
        return;
    };
    let s = Server::start(&["--rules", "rules/default.ron", "--map", "maps/polymap-imdf"]);
    let b = Browser::start(&driver, &chromium);
    b.cmd("/url", json!({"url": s.base}));
    b.wait_for("the map", "return document.body.dataset.ready === '1'");
    let labels = b.js("return [...document.querySelectorAll('#map text')].map(t => t.textContent)");
    let labels: Vec<String> = serde_json::from_value(labels).expect("texts");
    assert!(!labels.is_empty(), "some labels are drawn");
    let uuid = |t: &str| t.len() >= 32 && t.chars().filter(|c| *c == '-').count() == 4;
    assert!(
        !labels.iter().any(|t| uuid(t)),
        "a UUID as a label: {labels:?}"
    );
    // No two drawn labels overlap (their rendered boxes).
    let overlaps = b.js(
        "const r = [...document.querySelectorAll('#map text')].map(t => t.getBBox()); let n = 0; \
         for (let i = 0; i < r.length; i++) for (let j = i + 1; j < r.length; j++) { \
           const a = r[i], c = r[j]; \
           if (a.x < c.x + c.width && c.x < a.x + a.width && a.y < c.y + c.height && c.y < a.y + a.height) n++; } \
         return n",
    );
    assert_eq!(overlaps, json!(0), "labels drawn on top of each other");
    // Several levels: a selector, and picking another level draws other areas.
    let options = b.js("return document.querySelectorAll('#level option').length");
    assert!(
        options.as_u64().unwrap_or(0) >= 2,
        "levels offered: {options}"
    );
    assert_eq!(
        b.js("return document.getElementById('level-box').hidden"),
        json!(false)
    );
    let ids = "return [...document.querySelectorAll('#map path')].map(p => p.dataset.id).sort().join(' ')";
    let before = b.js(ids);
    b.js("const s = document.getElementById('level'); s.selectedIndex = (s.selectedIndex + 1) % s.options.length; s.dispatchEvent(new Event('change')); return true");
    let after = b.js(ids);
    assert_ne!(before, after, "another level shows other areas");
    eprintln!("screenshot: {}", b.screenshot("imdf-level.png").display());
}
