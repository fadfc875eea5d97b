//! `beliefnav serve`: a long-running HTTP service for navigation stacks. One engine per map is
//! kept loaded, all on one compiled rule set, each reloaded when its files change ([`fleet`],
//! [`reload`]; the maps and their ids: [`catalog`]); every request grounds or plans on one of
//! them under the limits of [`Limits`]. Endpoints are in [`api`], health and metrics in
//! [`status`] and [`metrics`], the page for people in [`page`].

mod api;
mod catalog;
mod conn;
mod fleet;
mod geo;
mod metrics;
mod page;
mod reload;
mod status;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use axum::http::{HeaderName, Request};
use beliefnav_engine::pose::{Frame, Transform};
use clap::{Args, ValueEnum};
use miette::{IntoDiagnostic, Result};
use tower_http::request_id::{
    MakeRequestId, PropagateRequestIdLayer, RequestId, SetRequestIdLayer,
};
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use tower_http::LatencyUnit;

pub use fleet::Build;

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum LogFormat {
    /// One human-readable line per event
    Text,
    /// One JSON object per event
    Json,
}

/// Flags of `beliefnav serve`.
#[derive(Args)]
pub struct ServeArgs {
    /// Rule file (RON), e.g. rules/default.ron; reloaded when it changes
    #[arg(long)]
    rules: PathBuf,
    /// Map file: .ron, .geojson/.json, .osm, or an IMDF folder; reloaded when it changes.
    /// Served under its file stem, or under ID with ID=PATH; repeat for several maps
    #[arg(long, value_name = "[ID=]PATH", value_parser = catalog::parse_map_flag,
          required_unless_present = "maps")]
    map: Vec<(String, PathBuf)>,
    /// Folder whose every map file and IMDF folder is served under its file stem (folder
    /// name); maps added to or removed from it are served or dropped without a restart
    #[arg(long, value_name = "DIR")]
    maps: Option<PathBuf>,
    /// One level of every map, as for `eval --level`
    #[arg(long, allow_hyphen_values = true)]
    level: Option<String>,
    /// Preferred language of IMDF labels, e.g. "en" (default) or "ru"
    #[arg(long)]
    lang: Option<String>,
    /// Address to listen on; port 0 picks a free port (the bound address is printed)
    #[arg(long, default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// Map-to-robot frame: TX,TY[,ROTATION_DEG[,SCALE]] (robot = scale·R·map + T)
    #[arg(long, value_name = "TX,TY[,ROT[,SCALE]]", allow_hyphen_values = true)]
    robot_frame: Option<String>,
    /// The same transform from a .ron or .json file: (translation: (x, y), rotation_deg, scale)
    #[arg(long, value_name = "FILE", conflicts_with = "robot_frame")]
    robot_frame_file: Option<PathBuf>,
    /// frame_id of the poses returned (nav2's global frame)
    #[arg(long, default_value = "map")]
    frame_id: String,
    /// Largest request body accepted, bytes
    #[arg(long, default_value_t = 16 * 1024)]
    max_body_bytes: usize,
    /// Longest phrase accepted, characters
    #[arg(long, default_value_t = 500)]
    max_phrase_chars: usize,
    /// Largest `top` a request may ask for
    #[arg(long, default_value_t = 100)]
    max_top: usize,
    /// Time one grounding or plan may take before the request fails with 503, milliseconds
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..))]
    timeout_ms: u64,
    /// Time a client has to send a request's headers (and, between requests, to start the
    /// next one) before its connection is closed, milliseconds
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    header_timeout_ms: u64,
    /// Time a client has to send a request's body once its headers are in, milliseconds
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    body_timeout_ms: u64,
    /// For tests of the time limits: every grounding and plan first sleeps this long, so that
    /// "the work outlasts --timeout-ms" holds on any machine, in any build (milliseconds)
    #[arg(long, hide = true, default_value_t = 0)]
    debug_work_delay_ms: u64,
    /// Most areas a served map may have (checked before each build, reloads included)
    #[arg(long, default_value_t = 500_000)]
    max_areas: usize,
    /// Most pairs of areas on one level whose bounding boxes meet (checked before each build:
    /// the build's memory grows with them; copies of one polygon make their square)
    #[arg(long, default_value_t = 4_000_000)]
    max_area_pairs: u64,
    /// Groundings and plans running at once; more wait for a slot within --timeout-ms, then 503
    #[arg(long, default_value_t = 8)]
    max_concurrent: usize,
    /// How often the rule and map files are checked for changes, milliseconds (0: never)
    #[arg(long, default_value_t = 250)]
    reload_poll_ms: u64,
    /// Threads for HTTP (grounding runs on its own pool, up to --max-concurrent threads)
    #[arg(long, default_value_t = 1)]
    http_threads: usize,
    /// Log filter (tracing's EnvFilter syntax); RUST_LOG overrides it
    #[arg(long, default_value = "info")]
    log: String,
    #[arg(long, value_enum, default_value = "text")]
    log_format: LogFormat,
}

/// The request limits, all set by flags.
#[derive(Debug, Clone)]
pub struct Limits {
    pub max_body_bytes: usize,
    pub body_timeout: Duration,
    pub max_phrase_chars: usize,
    pub max_top: usize,
    pub timeout: Duration,
    pub max_concurrent: usize,
    /// Sleep before each piece of work (`--debug-work-delay-ms`, tests only).
    pub work_delay: Duration,
}

/// Runs the server until SIGTERM or Ctrl-C; `max_file_bytes` bounds every file it reads.
pub fn run(args: ServeArgs, build: Arc<dyn Build>, max_file_bytes: u64) -> Result<()> {
    init_logs(&args.log, args.log_format);
    let transform = match (&args.robot_frame, &args.robot_frame_file) {
        (Some(t), _) => Transform::parse(t)?,
        (_, Some(f)) => Transform::load(f)?,
        _ => Transform::default(),
    };
    let frame = Frame {
        frame_id: args.frame_id.clone(),
        transform,
    };
    let config = fleet::Config {
        rules: args.rules.clone(),
        maps: args.map.clone(),
        dir: args.maps.clone(),
        level: args.level.clone(),
        lang: args.lang.clone(),
        bounds: reload::Bounds {
            max_file_bytes,
            max_areas: args.max_areas,
            max_area_pairs: args.max_area_pairs,
        },
        frame,
        frame_from_flag: args.robot_frame.is_some() || args.robot_frame_file.is_some(),
    };
    let limits = Limits {
        max_body_bytes: args.max_body_bytes,
        body_timeout: Duration::from_millis(args.body_timeout_ms),
        max_phrase_chars: args.max_phrase_chars,
        max_top: args.max_top.max(1),
        timeout: Duration::from_millis(args.timeout_ms),
        max_concurrent: args.max_concurrent.max(1),
        work_delay: Duration::from_millis(args.debug_work_delay_ms),
    };
    // One HTTP thread by default: its work per request is small, and on a busy 2-core machine
    // every extra thread waking to steal tasks costs a context switch per request.
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(args.http_threads.max(1))
        .enable_all()
        // Grounding runs on the blocking pool, bounded by --max-concurrent; a few spare threads
        // keep file reads of the reloader from waiting behind it.
        .max_blocking_threads(limits.max_concurrent + 4)
        .build()
        .into_diagnostic()?;
    let served = runtime.block_on(serve(config, build, limits, args));
    // Work still running on the blocking pool (a grounding past its timeout, a reload) must not
    // keep a stopped server alive: dropping the runtime would wait for it without end.
    runtime.shutdown_timeout(Duration::from_secs(2));
    served
}

async fn serve(
    config: fleet::Config,
    build: Arc<dyn Build>,
    limits: Limits,
    args: ServeArgs,
) -> Result<()> {
    let started = std::time::Instant::now();
    // Built on the blocking pool: the maps are built on threads of their own.
    let fleet = tokio::task::spawn_blocking(move || fleet::Fleet::load(config, build))
        .await
        .into_diagnostic()??;
    let fleet = Arc::new(fleet);
    tracing::info!(
        maps = fleet.slots().len(),
        ms = started.elapsed().as_millis() as u64,
        "loaded"
    );
    let state = api::AppState::new(fleet.clone(), limits);
    if args.reload_poll_ms > 0 {
        tokio::spawn(fleet::watch(
            fleet.clone(),
            Duration::from_millis(args.reload_poll_ms),
        ));
    }
    let x_request_id = HeaderName::from_static("x-request-id");
    let app = api::router(state.clone())
        .merge(page::router())
        .layer(axum::middleware::from_fn(api::json_errors))
        .layer(axum::middleware::from_fn_with_state(
            state.metrics.clone(),
            metrics::record,
        ))
        .layer(PropagateRequestIdLayer::new(x_request_id.clone()))
        .layer(
            TraceLayer::new_for_http().make_span_with(|req: &Request<_>| {
                let id = req
                    .extensions()
                    .get::<RequestId>()
                    .and_then(|id| id.header_value().to_str().ok())
                    .unwrap_or("-");
                tracing::info_span!("request", id = %id, method = %req.method(), path = %req.uri().path())
            })
            .on_request(())
            .on_response(DefaultOnResponse::new().level(tracing::Level::INFO).latency_unit(LatencyUnit::Micros)),
        )
        .layer(SetRequestIdLayer::new(x_request_id, Counter::default()))
        .layer(axum::middleware::map_request(bound_request_id))
        .layer(axum::middleware::from_fn(api::head_limit));
    let listener = tokio::net::TcpListener::bind(args.addr)
        .await
        .map_err(|e| {
            miette::miette!(
                help = "pick another port with --addr 127.0.0.1:PORT (0 picks a free one)",
                "cannot listen on `{}`: {e}",
                args.addr
            )
        })?;
    let bound = listener.local_addr().into_diagnostic()?;
    // Before the port is printed: whoever reads it may send SIGTERM at once.
    let stop = shutdown();
    // Printed on stdout (not only logged) so scripts and tests can read the port chosen.
    crate::emit(&format!("listening on http://{bound}"));
    tracing::info!(%bound, "serving");
    let header_timeout = Duration::from_millis(args.header_timeout_ms);
    conn::serve(listener, app, header_timeout, stop).await;
    tracing::info!("stopped");
    Ok(())
}

/// Resolves on SIGTERM or Ctrl-C; requests in flight are then finished before exiting.
///
/// Not an `async fn`: the handlers are installed when this is called, not when the accept loop
/// first polls the future. Installed lazily, a SIGTERM sent right after the port was printed
/// could come before them and kill the process without a graceful stop.
fn shutdown() -> impl std::future::Future<Output = ()> {
    #[cfg(unix)]
    let (interrupt, term) = {
        use tokio::signal::unix::{signal, SignalKind};
        (
            signal(SignalKind::interrupt()),
            signal(SignalKind::terminate()),
        )
    };
    async move {
        #[cfg(unix)]
        let (ctrl_c, term) = (wait_for(interrupt, "SIGINT"), wait_for(term, "SIGTERM"));
        #[cfg(not(unix))]
        let (ctrl_c, term) = (
            async {
                let _ = tokio::signal::ctrl_c().await;
            },
            std::future::pending::<()>(),
        );
        tokio::select! {
            _ = ctrl_c => {},
            _ = term => {},
        }
        tracing::info!("shutting down: finishing requests in flight");
    }
}

/// Waits for a signal whose handler was installed; never resolves when it could not be.
#[cfg(unix)]
async fn wait_for(installed: std::io::Result<tokio::signal::unix::Signal>, name: &str) {
    match installed {
        Ok(mut s) => {
            s.recv().await;
        }
        Err(e) => {
            tracing::warn!(error = %e, "cannot listen for {name}; the other signal still stops");
            std::future::pending::<()>().await
        }
    }
}

fn init_logs(filter: &str, format: LogFormat) {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env()
        .or_else(|_| EnvFilter::try_new(filter))
        .unwrap_or_else(|e| {
            crate::emit_err(&format!(
                "beliefnav: ignoring --log `{filter}`: {e}; logging at info"
            ));
            EnvFilter::new("info")
        });
    let logs = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    let _ = match format {
        LogFormat::Text => logs.with_ansi(false).try_init(),
        LogFormat::Json => logs.json().try_init(),
    };
}

/// Request ids `1`, `2`, ... unless the client sent its own `x-request-id`.
#[derive(Clone, Default)]
struct Counter(Arc<AtomicU64>);

impl MakeRequestId for Counter {
    fn make_request_id<B>(&mut self, _: &Request<B>) -> Option<RequestId> {
        let n = self.0.fetch_add(1, Ordering::Relaxed) + 1;
        Some(RequestId::new(n.to_string().parse().ok()?))
    }
}

/// Longest client `x-request-id` kept, bytes.
const MAX_REQUEST_ID: usize = 128;

/// Drops a client's `x-request-id` that is long or not printable ASCII, so that the counter
/// gives the request an id instead: it is echoed in the answer and written to every log line.
async fn bound_request_id(mut req: Request<axum::body::Body>) -> Request<axum::body::Body> {
    let bad =
        req.headers().get_all("x-request-id").iter().any(|v| {
            v.len() > MAX_REQUEST_ID || !v.as_bytes().iter().all(|b| b.is_ascii_graphic())
        });
    let many = req.headers().get_all("x-request-id").iter().count() > 1;
    if bad || many {
        req.headers_mut().remove("x-request-id");
    }
    req
}
