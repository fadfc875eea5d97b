//! Hot reload of the served rule and map files.
//!
//! The files are polled (size and modification time, then a SHA-256 of their bytes when those
//! moved) rather than watched with inotify: a poll works the same on every file system,
//! including the bind mounts and network shares robots' configs live on, and the cost is a
//! few `stat` calls per interval. A change is acted on once two polls in a row see the same
//! sizes and times, so a file caught half-written (an editor truncating then writing) is not
//! built. It then rebuilds the whole engine off the request path;
//! requests keep using the previous engine until the new one is ready, and a build that fails
//! keeps it, with the diagnostic kept for `/v1/health` and logged.

use std::path::{Path, PathBuf};
use std::sync::{Arc, RwLock};
use std::time::{Duration, SystemTime};

use beliefnav_engine::pose::Frame;
use beliefnav_engine::Engine;
use sha2::{Digest, Sha256};

use super::Builder;

/// Which files the engine is built from.
#[derive(Debug, Clone)]
pub struct Source {
    pub rules: PathBuf,
    pub map: PathBuf,
    pub level: Option<String>,
    pub lang: Option<String>,
}

/// One engine as loaded, with what it was loaded from.
pub struct Loaded {
    pub engine: Engine,
    pub frame: Frame,
    pub rules_hash: String,
    pub map_hash: String,
    pub loaded_at: SystemTime,
    /// 1 for the engine loaded at start, +1 per successful reload.
    pub generation: u64,
}

/// A reload that failed: the previous engine stays in use.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReloadError {
    /// Seconds since the Unix epoch.
    pub at: u64,
    /// The diagnostic as `eval` would print it, without colours.
    pub message: String,
}

/// The engine in use and the reload history.
pub struct Engines {
    source: Source,
    build: Arc<Builder>,
    /// The poses' frame as the flags gave it; without `--robot-frame`, each engine's map
    /// supplies the transform (its `robot_frame`), so an edited map moves the poses too.
    frame: Frame,
    frame_from_flag: bool,
    /// The engine and the last reload error under one lock, so health reads them together.
    state: RwLock<(Arc<Loaded>, Option<ReloadError>)>,
    /// What the current engine was built from, and a change seen once but not yet acted on.
    stamps: std::sync::Mutex<(Stamp, Option<Stamp>)>,
}

impl Engines {
    /// Builds the first engine; a failure here stops the server from starting.
    pub fn load(
        source: Source,
        build: Arc<Builder>,
        frame: Frame,
        frame_from_flag: bool,
    ) -> miette::Result<Engines> {
        let stamp = Stamp::of(&source);
        let engine = build(&source)?;
        let loaded = Loaded {
            frame: frame_of(&frame, frame_from_flag, &engine),
            engine,
            rules_hash: hash_path(&source.rules),
            map_hash: hash_path(&source.map),
            loaded_at: SystemTime::now(),
            generation: 1,
        };
        Ok(Engines {
            source,
            build,
            frame,
            frame_from_flag,
            state: RwLock::new((Arc::new(loaded), None)),
            stamps: std::sync::Mutex::new((stamp, None)),
        })
    }

    /// The engine to answer a request with.
    pub fn current(&self) -> Arc<Loaded> {
        self.snapshot().0
    }

    /// The engine and the last reload error, read together.
    pub fn snapshot(&self) -> (Arc<Loaded>, Option<ReloadError>) {
        self.state.read().unwrap_or_else(|p| p.into_inner()).clone()
    }

    fn set(&self, loaded: Option<Loaded>, error: Option<ReloadError>) {
        let mut state = self.state.write().unwrap_or_else(|p| p.into_inner());
        if let Some(l) = loaded {
            state.0 = Arc::new(l);
        }
        state.1 = error;
    }

    pub fn source(&self) -> &Source {
        &self.source
    }

    /// Rebuilds the engine when a file changed since the last look; `Some(true)` when a new
    /// engine is in use, `Some(false)` when the rebuild failed, `None` when nothing changed.
    pub fn reload_if_changed(&self) -> Option<bool> {
        let stamp = Stamp::of(&self.source);
        {
            let mut stamps = self.stamps.lock().unwrap_or_else(|p| p.into_inner());
            let (applied, pending) = &mut *stamps;
            if *applied == stamp {
                *pending = None;
                return None;
            }
            if pending.as_ref() != Some(&stamp) {
                // Seen for the first time: wait one interval for the writes to settle.
                *pending = Some(stamp);
                return None;
            }
            *applied = pending.take().expect("just compared");
        }
        let (old, old_error) = self.snapshot();
        let (rules_hash, map_hash) = (hash_path(&self.source.rules), hash_path(&self.source.map));
        // Touched but not changed (an editor saving the same text): nothing to rebuild, unless
        // the last attempt failed and the error must be re-checked.
        if rules_hash == old.rules_hash && map_hash == old.map_hash && old_error.is_none() {
            return None;
        }
        match (self.build)(&self.source) {
            Ok(engine) => {
                let loaded = Loaded {
                    frame: frame_of(&self.frame, self.frame_from_flag, &engine),
                    engine,
                    rules_hash,
                    map_hash,
                    loaded_at: SystemTime::now(),
                    generation: old.generation + 1,
                };
                tracing::info!(
                    generation = loaded.generation,
                    rules_hash = %loaded.rules_hash,
                    map_hash = %loaded.map_hash,
                    "reloaded rules and map"
                );
                self.set(Some(loaded), None);
                Some(true)
            }
            Err(report) => {
                let message = render(&report);
                tracing::error!(
                    generation = old.generation,
                    "reload failed, still serving the last good rules and map:\n{message}"
                );
                let at = SystemTime::now()
                    .duration_since(SystemTime::UNIX_EPOCH)
                    .map_or(0, |d| d.as_secs());
                self.set(None, Some(ReloadError { at, message }));
                Some(false)
            }
        }
    }
}

/// The flag's frame, or the map's `robot_frame` when no flag gave one.
fn frame_of(flag: &Frame, from_flag: bool, engine: &Engine) -> Frame {
    match engine.map.robot_frame {
        Some(t) if !from_flag => Frame {
            frame_id: flag.frame_id.clone(),
            transform: t,
        },
        _ => flag.clone(),
    }
}

/// Polls the files every `every` until the server stops.
pub async fn watch(engines: Arc<Engines>, every: Duration) {
    let mut tick = tokio::time::interval(every);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        tick.tick().await;
        let e = engines.clone();
        // Rules compile in tens of milliseconds: off the async threads.
        if let Err(err) = tokio::task::spawn_blocking(move || e.reload_if_changed()).await {
            tracing::error!(error = %err, "the reload task failed");
        }
    }
}

/// A diagnostic as text, with its source snippet, help and no colours (for JSON and logs).
pub fn render(report: &miette::Report) -> String {
    let mut out = String::new();
    let handler =
        miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor());
    match handler.render_report(&mut out, report.as_ref()) {
        Ok(()) => out.trim_end().to_string(),
        Err(_) => format!("{report:?}"),
    }
}

/// Size and modification time of every file the engine reads (an IMDF map is a folder).
#[derive(Debug, PartialEq, Eq)]
struct Stamp(Vec<(PathBuf, Option<(u64, SystemTime)>)>);

impl Stamp {
    fn of(source: &Source) -> Stamp {
        let mut files = Vec::new();
        for p in [&source.rules, &source.map] {
            files.extend(files_of(p).into_iter().map(|f| {
                let meta = std::fs::metadata(&f).ok();
                let m = meta.and_then(|m| Some((m.len(), m.modified().ok()?)));
                (f, m)
            }));
        }
        Stamp(files)
    }
}

/// The file itself, or the files of a folder in name order.
fn files_of(path: &Path) -> Vec<PathBuf> {
    if !path.is_dir() {
        return vec![path.to_path_buf()];
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(path)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// SHA-256 of a file, or of a folder's file names and contents; `"unreadable"` when it cannot
/// be read (the build reports why).
pub fn hash_path(path: &Path) -> String {
    let mut h = Sha256::new();
    let dir = path.is_dir();
    for f in files_of(path) {
        if dir {
            h.update(f.file_name().map(|n| n.as_encoded_bytes()).unwrap_or(b""));
            h.update([0]);
        }
        match std::fs::read(&f) {
            Ok(bytes) => {
                h.update((bytes.len() as u64).to_le_bytes());
                h.update(&bytes);
            }
            Err(_) => return "unreadable".into(),
        }
    }
    let digest = h.finalize();
    digest.iter().map(|b| format!("{b:02x}")).collect()
}
