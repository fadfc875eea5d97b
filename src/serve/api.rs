//! The `/v1` endpoints, their request and response types, and the JSON errors.
//!
//! Every endpoint that works on a map exists twice: `/v1/maps/{id}/ground` on the map `id`,
//! and `/v1/ground` on the one map served (an error naming the ids when several are).
//!
//! Every failure a client can cause is a 4xx (or a 503 for a limit) with a body
//! `{code, message, help?, span?}`; request bodies are parsed here rather than by axum's `Json`
//! so that a bad body gets the same error shape, with the place it went wrong.

use std::sync::Arc;

use axum::body::{Body, Bytes};
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use beliefnav_engine::map::geometry::P2;
use beliefnav_engine::plan::Planner;
use beliefnav_engine::pose::{self, GoalPose};
use beliefnav_engine::result::{Grounding, Plan};
use beliefnav_engine::GroundError;
use serde::{Deserialize, Serialize};
use serde_json::json;
use tokio::sync::Semaphore;

use super::fleet::{Fleet, Loaded, Lookup};
use super::geo::{self, Coords};
use super::metrics::Metrics;
use super::Limits;

#[derive(Clone)]
pub struct AppState {
    pub fleet: Arc<Fleet>,
    pub metrics: Metrics,
    limits: Arc<Limits>,
    /// Groundings and plans running now. A semaphore rather than tower's concurrency limit:
    /// the permit moves into the blocking task, so a request that timed out keeps its slot until
    /// its work really ends and timed-out work cannot pile up behind the limit.
    pub(super) work: Arc<Semaphore>,
}

impl AppState {
    pub fn new(fleet: Arc<Fleet>, limits: Limits) -> Self {
        AppState {
            fleet,
            metrics: Metrics::default(),
            work: Arc::new(Semaphore::new(limits.max_concurrent)),
            limits: Arc::new(limits),
        }
    }
}

pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/v1/ground", post(ground))
        .route("/v1/plan", post(plan))
        .route("/v1/svg", post(svg))
        .route("/v1/map", get(map))
        .route("/v1/maps", get(super::status::list_maps))
        .route("/v1/maps/{id}", get(map_by_id))
        .route("/v1/maps/{id}/ground", post(ground_by_id))
        .route("/v1/maps/{id}/plan", post(plan_by_id))
        .route("/v1/maps/{id}/svg", post(svg_by_id))
        .route("/v1/health", get(super::status::health))
        .route("/metrics", get(super::status::metrics))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .with_state(state)
}

/// A failure answered as JSON.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    code: &'static str,
    message: String,
    help: Option<String>,
    span: Option<[usize; 2]>,
}

impl ApiError {
    pub(super) fn new(status: StatusCode, code: &'static str, message: impl Into<String>) -> Self {
        ApiError {
            status,
            code,
            message: message.into(),
            help: None,
            span: None,
        }
    }

    pub(super) fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    fn span(mut self, span: [usize; 2]) -> Self {
        self.span = Some(span);
        self
    }

    fn unprocessable(code: &'static str, message: impl Into<String>) -> Self {
        ApiError::new(StatusCode::UNPROCESSABLE_ENTITY, code, message)
    }

    /// A map lookup that failed (unknown area id), with its did-you-mean.
    fn from_map(e: beliefnav_engine::map::MapError) -> Self {
        use miette::Diagnostic;
        let help = e.help().map(|h| h.to_string());
        let message = match e {
            beliefnav_engine::map::MapError::Invalid { message, .. } => message,
            other => other.to_string(),
        };
        let mut err = ApiError::unprocessable("unknown_area", message);
        err.help = help;
        err
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut body = json!({"code": self.code, "message": self.message});
        if let Some(h) = self.help {
            body["help"] = json!(h);
        }
        if let Some(s) = self.span {
            body["span"] = json!(s);
        }
        let mut res = (self.status, Json(body)).into_response();
        if self.status == StatusCode::SERVICE_UNAVAILABLE {
            res.headers_mut()
                .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
        }
        res
    }
}

async fn not_found() -> ApiError {
    ApiError::new(StatusCode::NOT_FOUND, "not_found", "no such endpoint").help(
        "endpoints: POST /v1/ground, POST /v1/plan, POST /v1/svg, GET /v1/map, GET /v1/maps, POST /v1/maps/{id}/ground, POST /v1/maps/{id}/plan, POST /v1/maps/{id}/svg, GET /v1/maps/{id}, GET /v1/health, GET /metrics, GET /",
    )
}

/// Most map ids an error lists before "and N more".
const IDS_SHOWN: usize = 20;

/// `ids` as "`a`, `b` and 3 more" (GET /v1/maps lists them all).
fn id_list(ids: &[String]) -> String {
    let shown: Vec<String> = ids
        .iter()
        .take(IDS_SHOWN)
        .map(|i| format!("`{i}`"))
        .collect();
    match ids.len().saturating_sub(IDS_SHOWN) {
        0 => shown.join(", "),
        more => format!(
            "{} and {more} more (GET /v1/maps lists them)",
            shown.join(", ")
        ),
    }
}

impl ApiError {
    /// Why a request finds no map to work on, as the answer says it; `endpoint` is the
    /// endpoint's last part (`ground`, `plan`, `svg`, or "" for the map itself).
    fn from_lookup(lookup: Lookup, wanted: Option<&str>, endpoint: &str) -> ApiError {
        let by_id = |id: &str| match endpoint {
            "" => format!("GET /v1/maps/{id}"),
            e => format!("POST /v1/maps/{id}/{e}"),
        };
        match lookup {
            Lookup::Unknown { suggestion, ids } => {
                let wanted = crate::render::printable(wanted.unwrap_or(""), 80);
                let help = match (suggestion, ids.is_empty()) {
                    (Some(s), _) => format!("did you mean `{s}`? the maps served are {}", id_list(&ids)),
                    (None, true) => "no map is served: see GET /v1/health".to_string(),
                    (None, false) => format!("the maps served are {}", id_list(&ids)),
                };
                ApiError::new(StatusCode::NOT_FOUND, "unknown_map", format!("no map has the id `{wanted}`"))
                    .help(help)
            }
            Lookup::Unavailable { id, error } => ApiError::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "map_unavailable",
                format!("map `{id}` has not loaded: {}", error.as_deref().unwrap_or("it is being built")),
            )
            .help("GET /v1/health shows the whole diagnostic; the map is served once an edit of it loads"),
            Lookup::Several(ids) => ApiError::new(
                StatusCode::BAD_REQUEST,
                "map_required",
                format!("{} maps are served: this endpoint does not say which", ids.len()),
            )
            .help(format!("use {} with the map's id, one of {}", by_id("{id}"), id_list(&ids))),
            Lookup::None => ApiError::new(StatusCode::SERVICE_UNAVAILABLE, "no_map", "no map is served")
                .help("add a map file to the --maps folder; GET /v1/health says what did not load"),
        }
    }
}

/// The engine of map `id`, or the error saying why there is none.
fn by_id(state: &AppState, id: &str, endpoint: &str) -> Result<Arc<Loaded>, ApiError> {
    state
        .fleet
        .get(id)
        .map_err(|l| ApiError::from_lookup(l, Some(id), endpoint))
}

/// The engine of the one map served, for the endpoints without an id.
fn the_only(state: &AppState, endpoint: &str) -> Result<Arc<Loaded>, ApiError> {
    state
        .fleet
        .only()
        .map_err(|l| ApiError::from_lookup(l, None, endpoint))
}

async fn method_not_allowed(req: axum::extract::Request) -> ApiError {
    let (method, path) = (req.method().clone(), req.uri().path().to_string());
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        format!(
            "`{}` does not take {method}",
            crate::render::printable(&path, 200)
        ),
    )
    .help("POST /v1/ground, /v1/plan, /v1/svg and /v1/maps/{id}/ground, /plan, /svg take a JSON body; GET /v1/map, /v1/maps, /v1/maps/{id}, /v1/health, /metrics and / take none")
}

/// The most bytes the headers of one request may take (names and values).
pub const MAX_HEAD_BYTES: usize = 64 * 1024;

/// Refuses a request whose headers are larger than [`MAX_HEAD_BYTES`], as JSON 431. hyper's own
/// bound (its read buffer, about 400 KB) holds only when the head arrives in pieces: one that
/// arrives whole is parsed whatever its size.
pub async fn head_limit(req: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let bytes: usize = req
        .headers()
        .iter()
        .map(|(name, value)| name.as_str().len() + value.len() + 4)
        .sum();
    if bytes > MAX_HEAD_BYTES {
        return ApiError::new(
            StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE,
            "headers_too_large",
            format!(
                "the request's headers are too large ({bytes} bytes, at most {MAX_HEAD_BYTES})"
            ),
        )
        .help("send smaller headers; the query goes in the JSON body")
        .into_response();
    }
    next.run(req).await
}

/// Any error answer that is not JSON (one a layer or extractor of axum or tower-http made) as
/// the JSON `{code, message}` of every other error, keeping its status and headers.
pub async fn json_errors(req: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let res = next.run(req).await;
    let status = res.status();
    let is_json = res
        .headers()
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/json"));
    if !(status.is_client_error() || status.is_server_error()) || is_json {
        return res;
    }
    let (mut parts, body) = res.into_parts();
    let text = match axum::body::to_bytes(body, 4096).await {
        Ok(b) => String::from_utf8_lossy(&b).trim().to_string(),
        Err(_) => String::new(),
    };
    let reason = status.canonical_reason().unwrap_or("error");
    let code = reason.to_lowercase().replace([' ', '-'], "_");
    let message = if text.is_empty() {
        reason.to_lowercase()
    } else {
        lowercase_first(&crate::render::printable(&text, 500))
    };
    let body = json!({"code": code, "message": message}).to_string();
    parts.headers.remove(header::CONTENT_LENGTH);
    parts.headers.insert(
        header::CONTENT_TYPE,
        header::HeaderValue::from_static("application/json"),
    );
    Response::from_parts(parts, Body::from(body))
}

/// "Failed to ..." (axum's rejections) as "failed to ...": messages are lowercase.
fn lowercase_first(text: &str) -> String {
    let mut c = text.chars();
    match c.next() {
        Some(f) => f.to_lowercase().chain(c).collect(),
        None => String::new(),
    }
}

/// Reads a request body of at most `max_body_bytes` within `body_timeout`: a client that
/// stops sending mid-body gets a 408 instead of holding its connection.
async fn read_body(body: Body, limits: &Limits) -> Result<Bytes, ApiError> {
    use http_body_util::BodyExt;
    let limited = http_body_util::Limited::new(body, limits.max_body_bytes);
    match tokio::time::timeout(limits.body_timeout, limited.collect()).await {
        Ok(Ok(collected)) => Ok(collected.to_bytes()),
        Ok(Err(e))
            if e.downcast_ref::<http_body_util::LengthLimitError>()
                .is_some() =>
        {
            Err(ApiError::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                "body_too_large",
                format!("the request body is over {} bytes", limits.max_body_bytes),
            )
            .help("send a shorter phrase, or start the server with a larger --max-body-bytes"))
        }
        Ok(Err(e)) => Err(ApiError::new(
            StatusCode::BAD_REQUEST,
            "bad_body",
            format!("cannot read the request body: {e}"),
        )),
        Err(_) => Err(ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            "body_timeout",
            format!(
                "the request body did not arrive within {} ms",
                limits.body_timeout.as_millis()
            ),
        )
        .help("send the whole body at once, or start the server with a larger --body-timeout-ms")),
    }
}

/// Reads and parses a JSON body, mapping every failure to an [`ApiError`] pointing into it.
async fn parse_body<T: serde::de::DeserializeOwned>(
    body: Body,
    limits: &Limits,
) -> Result<T, ApiError> {
    let bytes = read_body(body, limits).await?;
    serde_json::from_slice(&bytes).map_err(|e| {
        let text = String::from_utf8_lossy(&bytes);
        let at = offset_of(&text, e.line(), e.column());
        ApiError::unprocessable("bad_json", format!("invalid request body: {e}"))
            .help(r#"send a JSON object such as {"text": "the meeting room near the north exit"}"#)
            .span([at, (at + 1).min(bytes.len())])
    })
}

/// Byte offset of a 1-based line and column (serde_json's positions).
fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + col.saturating_sub(1)).min(text.len())
}

/// Where the robot stands, in the pose frame (the robot's map frame).
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct At {
    pub x: f64,
    pub y: f64,
    /// The robot's heading in its own frame, degrees counter-clockwise from its +x: the frame
    /// of "the room on your left" (without it such phrases are `partial`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
}

#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
enum PlannerName {
    #[default]
    Shortest,
    Dfs,
}

impl From<PlannerName> for Planner {
    fn from(p: PlannerName) -> Planner {
        match p {
            PlannerName::Shortest => Planner::Shortest,
            PlannerName::Dfs => Planner::Dfs,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundRequest {
    text: String,
    /// Area id the robot is in; else the area containing `at`; else the map's start.
    #[serde(default)]
    from: Option<String>,
    #[serde(default)]
    at: Option<At>,
    #[serde(default)]
    top: Option<usize>,
    #[serde(default)]
    planner: PlannerName,
}

/// `eval --format json`'s grounding with what a robot and the page need on top.
#[derive(Serialize)]
struct GroundResponse {
    /// The version of `schema/grounding.v1.json` this body follows.
    schema_version: u32,
    #[serde(flatten)]
    grounding: Grounding,
    /// The goal pose in the robot frame (absent without a goal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pose: Option<GoalPose>,
    /// The final belief of every area with mass, for heatmaps.
    belief: Vec<AreaMass>,
    /// The request's `at`, echoed with the area it resolved to.
    #[serde(skip_serializing_if = "Option::is_none")]
    at: Option<AtEcho>,
}

#[derive(Serialize)]
struct AreaMass {
    id: String,
    p: f64,
}

#[derive(Serialize)]
struct AtEcho {
    #[serde(flatten)]
    at: At,
    area: String,
}

/// A 200 answer with `value` as its JSON body.
fn json_body<T: Serialize>(value: &T) -> Result<Response, ApiError> {
    let bytes = serde_json::to_vec(value).map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            format!("cannot write the answer as JSON: {e}"),
        )
    })?;
    Ok(([(header::CONTENT_TYPE, "application/json")], bytes).into_response())
}

/// Runs `work` on `loaded` on the blocking pool under the concurrency and time limits.
async fn bounded<T, F>(state: &AppState, loaded: Arc<Loaded>, work: F) -> Result<T, ApiError>
where
    T: Send + 'static,
    F: FnOnce(&Loaded) -> Result<T, ApiError> + Send + 'static,
{
    // The time limit covers waiting for a slot and the work: a burst queues briefly instead of
    // failing, and a request that cannot start in time fails at once rather than late.
    let timeout = state.limits.timeout;
    let deadline = tokio::time::Instant::now() + timeout;
    let overloaded = || {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "overloaded",
            format!(
                "no slot came free within {} ms: {} requests are being answered",
                timeout.as_millis(),
                state.limits.max_concurrent
            ),
        )
        .help("retry shortly, or start the server with a larger --max-concurrent")
    };
    let permit = match tokio::time::timeout_at(deadline, state.work.clone().acquire_owned()).await {
        Ok(Ok(permit)) => permit,
        _ => return Err(overloaded()),
    };
    let delay = state.limits.work_delay;
    let task = tokio::task::spawn_blocking(move || {
        if !delay.is_zero() {
            std::thread::sleep(delay);
        }
        let out = work(&loaded);
        drop(permit);
        out
    });
    match tokio::time::timeout_at(deadline, task).await {
        Ok(Ok(out)) => out,
        Ok(Err(join)) => {
            tracing::error!(error = %join, "a request's work panicked");
            Err(ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                "internal",
                "the engine failed on this request",
            )
            .help("this is a bug: please report the request body"))
        }
        Err(_) => Err(ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "timeout",
            format!("the request took longer than {} ms", timeout.as_millis()),
        )
        .help("shorten the phrase, or start the server with a larger --timeout-ms")),
    }
}

fn check_text(text: &str, limits: &Limits) -> Result<(), ApiError> {
    let n = text.chars().count();
    if n > limits.max_phrase_chars {
        return Err(ApiError::unprocessable(
            "phrase_too_long",
            format!(
                "the phrase has {n} characters, over the limit of {}",
                limits.max_phrase_chars
            ),
        )
        .help("say the destination in fewer words, or start the server with a larger --max-phrase-chars")
        .span([text.char_indices().nth(limits.max_phrase_chars).map_or(0, |c| c.0), text.len()]));
    }
    Ok(())
}

/// Checks a ground request before any work is queued for it.
fn check_ground(req: &GroundRequest, limits: &Limits) -> Result<(), ApiError> {
    check_text(&req.text, limits)?;
    if let Some(top) = req.top.filter(|&t| t > limits.max_top) {
        return Err(ApiError::unprocessable(
            "top_too_large",
            format!("`top` is {top}, over the limit of {}", limits.max_top),
        )
        .help("ask for fewer ranked areas, or start the server with a larger --max-top"));
    }
    if let Some(at) = &req.at {
        let fine = [Some(at.x), Some(at.y), at.heading_deg]
            .into_iter()
            .flatten()
            .all(f64::is_finite);
        if !fine {
            return Err(ApiError::unprocessable(
                "bad_at",
                "`at` has a number that is not finite",
            ));
        }
    }
    Ok(())
}

/// Grounds and plans one request. The start is resolved by the query, as for every front end
/// ([`beliefnav_engine::Query::start`]): `from`, else the area containing `at`, else the map's
/// start. Also returns `at` echoed with its area.
fn ground_in(
    loaded: &Loaded,
    req: &GroundRequest,
) -> Result<(Grounding, Option<AtEcho>), ApiError> {
    let engine = &loaded.engine;
    let k = match req.top {
        Some(k) if k > 0 => k,
        _ => engine.rules.file.result.top_k,
    };
    // `at` in map metres; with a heading it is also the frame of "on your left".
    let point = req
        .at
        .as_ref()
        .map(|at| loaded.frame.transform.invert(P2::new(at.x, at.y)));
    let robot = req.at.as_ref().zip(point).and_then(|(at, p)| {
        Some(beliefnav_engine::Pose {
            x: p.x,
            y: p.y,
            heading_deg: at.heading_deg? - loaded.frame.transform.rotation_deg,
        })
    });
    let from = match req.from.as_deref() {
        Some(given) => Some(
            crate::areas::resolve_id(&engine.map, given, "`from`").map_err(ApiError::from_map)?,
        ),
        None => None,
    };
    let mut query = beliefnav_engine::Query::new(&req.text)
        .from_opt(from.as_deref())
        .at_opt(robot)
        .top(k)
        .plan(req.planner.into());
    if let Some(p) = point {
        query = query.standing(p.x, p.y);
    }
    let outside = |x: f64, y: f64| {
        let at = req.at.as_ref().expect("only a pose can be outside");
        ApiError::unprocessable(
            "at_outside_map",
            format!(
                "`at` ({}, {}) is in no area of the map (map metres ({x:.2}, {y:.2}))",
                at.x, at.y
            ),
        )
        .help("give `from` with the id of the area the robot is in, or check --robot-frame")
    };
    // The area `at` stands in, echoed when it is the start (no `from`).
    let at_echo = match (&req.from, &req.at) {
        (None, Some(at)) => {
            let start = query.start(&engine.map).map_err(|e| match e {
                GroundError::Outside { x, y } => outside(x, y),
                GroundError::Start(e) => ApiError::from_map(e),
                e @ GroundError::Parse(_) => ApiError::unprocessable("parse_error", e.to_string()),
            })?;
            start.map(|i| AtEcho {
                at: *at,
                area: engine.map.areas[i].id.clone(),
            })
        }
        _ => None,
    };
    let g = engine.ground(query).map_err(|e| match e {
        GroundError::Parse(e) => {
            let s = e.span;
            ApiError::unprocessable("parse_error", e.message.clone())
                .help(e.help.clone().unwrap_or_else(|| e.label.clone()))
                .span([s.offset(), s.offset() + s.len()])
        }
        GroundError::Start(e) => ApiError::from_map(e),
        GroundError::Outside { x, y } => outside(x, y),
    })?;
    Ok((g, at_echo))
}

async fn ground(State(state): State<AppState>, body: Body) -> Result<Response, ApiError> {
    let loaded = the_only(&state, "ground")?;
    ground_on(state, loaded, body).await
}

async fn ground_by_id(
    State(state): State<AppState>,
    Path(id): Path<String>,
    body: Body,
) -> Result<Response, ApiError> {
    let loaded = by_id(&state, &id, "ground")?;
    ground_on(state, loaded, body).await
}

async fn ground_on(state: AppState, loaded: Arc<Loaded>, body: Body) -> Result<Response, ApiError> {
    let req: GroundRequest = parse_body(body, &state.limits).await?;
    check_ground(&req, &state.limits)?;
    bounded(&state, loaded, move |loaded| {
        let (g, at) = ground_in(loaded, &req)?;
        let pose = pose::goal_pose(&loaded.engine.map, &g, &loaded.frame);
        let belief = g
            .belief
            .iter()
            .map(|&(i, p)| AreaMass {
                id: loaded.engine.map.areas[i].id.clone(),
                p: (p * 1e6).round() / 1e6,
            })
            .collect();
        // Serialised here, on the grounding thread, to keep the HTTP thread free.
        json_body(&GroundResponse {
            schema_version: crate::SCHEMA_VERSION,
            grounding: g,
            pose,
            belief,
            at,
        })
    })
    .await
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    /// Start area id (default: the map's start).
    #[serde(default)]
    from: Option<String>,
    to: String,
    #[serde(default)]
    planner: PlannerName,
}

#[derive(Serialize)]
struct PlanResponse {
    plan: Plan,
    pose: GoalPose,
}

async fn plan(State(state): State<AppState>, body: Body) -> Result<Response, ApiError> {
    let loaded = the_only(&state, "plan")?;
    plan_on(state, loaded, body).await
}

async fn plan_by_id(
    State(state): State<AppState>,
    Path(id): Path<String>,
    body: Body,
) -> Result<Response, ApiError> {
    let loaded = by_id(&state, &id, "plan")?;
    plan_on(state, loaded, body).await
}

async fn plan_on(state: AppState, loaded: Arc<Loaded>, body: Body) -> Result<Response, ApiError> {
    let req: PlanRequest = parse_body(body, &state.limits).await?;
    bounded(&state, loaded, move |loaded| {
        let map = &loaded.engine.map;
        let to = crate::areas::resolve(map, &req.to, "`to`").map_err(ApiError::from_map)?;
        let from = match &req.from {
            Some(given) => {
                crate::areas::resolve(map, given, "`from`").map_err(ApiError::from_map)?
            }
            None => map.start.ok_or_else(|| {
                ApiError::unprocessable(
                    "no_start",
                    "the map has no start area and no `from` was given",
                )
                .help("give `from` with the id of the area the robot is in")
            })?,
        };
        let plan = loaded
            .engine
            .plan_between(from, to, req.planner.into())
            .ok_or_else(|| {
                ApiError::unprocessable(
                    "no_path",
                    format!(
                        "no door path joins `{}` and `{}`",
                        map.areas[from].id, map.areas[to].id
                    ),
                )
                .help("check the map's doors with `beliefnav check --map ...`")
            })?;
        let pose = pose::area_pose(map, to, Some(&plan), &loaded.frame);
        json_body(&PlanResponse { plan, pose })
    })
    .await
}

/// The engine's SVG heatmap of a grounding (the same body as `/v1/ground`).
async fn svg(State(state): State<AppState>, body: Body) -> Result<Response, ApiError> {
    let loaded = the_only(&state, "svg")?;
    svg_on(state, loaded, body).await
}

async fn svg_by_id(
    State(state): State<AppState>,
    Path(id): Path<String>,
    body: Body,
) -> Result<Response, ApiError> {
    let loaded = by_id(&state, &id, "svg")?;
    svg_on(state, loaded, body).await
}

async fn svg_on(state: AppState, loaded: Arc<Loaded>, body: Body) -> Result<Response, ApiError> {
    let req: GroundRequest = parse_body(body, &state.limits).await?;
    check_ground(&req, &state.limits)?;
    let picture = bounded(&state, loaded, move |loaded| {
        let (g, _) = ground_in(loaded, &req)?;
        Ok(beliefnav_engine::render::svg(
            &loaded.engine.map,
            Some(&g),
            900.0,
        ))
    })
    .await?;
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], picture).into_response())
}

#[derive(Deserialize)]
struct MapQuery {
    #[serde(default)]
    frame: Option<String>,
}

async fn map(
    State(state): State<AppState>,
    q: Result<Query<MapQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let coords = coords_of(q)?;
    let loaded = the_only(&state, "")?;
    Ok(Json(geo::feature_collection(&loaded.engine.map, coords)).into_response())
}

async fn map_by_id(
    State(state): State<AppState>,
    Path(id): Path<String>,
    q: Result<Query<MapQuery>, QueryRejection>,
) -> Result<Response, ApiError> {
    let coords = coords_of(q)?;
    let loaded = by_id(&state, &id, "")?;
    Ok(Json(geo::feature_collection(&loaded.engine.map, coords)).into_response())
}

/// The coordinates `?frame=` asks for.
fn coords_of(q: Result<Query<MapQuery>, QueryRejection>) -> Result<Coords, ApiError> {
    let q = q.map_err(|r| {
        ApiError::new(
            StatusCode::BAD_REQUEST,
            "bad_query",
            lowercase_first(&r.body_text()),
        )
        .help("give `?frame=wgs84` or `?frame=map`, once")
    })?;
    match q.frame.as_deref() {
        None | Some("wgs84") => Ok(Coords::Wgs84),
        Some("map") => Ok(Coords::Metres),
        Some(other) => Err(ApiError::unprocessable(
            "bad_frame",
            format!("unknown frame `{other}`"),
        )
        .help("use `?frame=wgs84` (the default) or `?frame=map` for map metres")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_count_bytes_of_earlier_lines() {
        assert_eq!(offset_of("{\n  \"x\": ]", 2, 8), 9);
        assert_eq!(offset_of("abc", 1, 1), 0);
        assert_eq!(offset_of("abc", 9, 9), 3);
    }
}
