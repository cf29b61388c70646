//! `autopark serve`: the lot as deployed. The space sensors publish occupancy to an MQTT
//! broker; the simulator runs on a real-time clock, takes every change into the
//! kernel's marking as it arrives (the seam `autopark::sim::live`) and re-plans as it
//! does for a scenario's timed events; the car's pose, plans and status go out on the
//! lot's topics (`live_topics.rs`).

use crate::live_feed::{FeedOptions, MqttFeed};
use crate::live_link::{lock, Counters, Link};
use crate::live_topics::Topics;
use crate::live_view::LiveView;
use anyhow::{bail, Context, Result};
use autopark::io::run_record::RunRecord;
use autopark::model::lot_state::SpaceState;
use autopark::sim::{simulate_live, SimOptions};
use serde::Serialize;
use serde_json::json;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Largest `--speed`: beyond it a step of the controller (0.05 s) is due every 50 us of
/// wall time, below the broker's own latency.
const MAX_SPEED: f64 = 1000.0;

/// Arguments of `autopark serve`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML); its `name` is the lot in the topics.
    scenario: PathBuf,
    /// The broker: mqtt://HOST:PORT (or mqtts://HOST:PORT with --tls-ca).
    #[arg(long)]
    broker: String,
    /// Simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// End when the car has parked or failed (otherwise keep the status and the live
    /// page up until interrupted).
    #[arg(long)]
    exit_when_done: bool,
    /// Also apply the scenario's timed events (by default only the sensors speak).
    #[arg(long)]
    events: bool,
    /// Write run.json (with the live counters), trajectory.csv and report.html here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Attempts to reach the broker at the start, with backoff (default: one, then a
    /// clear error).
    #[arg(long, default_value_t = 1)]
    retry: u32,
    /// A space whose last report is older than this (wall seconds) becomes unknown and
    /// is not planned into.
    #[arg(long)]
    ttl_s: Option<f64>,
    /// How long the car waits for a lost broker before the run fails, wall seconds.
    #[arg(long, default_value_t = 60.0)]
    link_timeout_s: f64,
    /// Wait after subscribing for the retained occupancy, wall milliseconds.
    #[arg(long, default_value_t = 300)]
    settle_ms: u64,
    /// Broker user name; the password is read from the environment variable
    /// AUTOPARK_MQTT_PASSWORD (never from the command line, which others can read).
    #[arg(long)]
    username: Option<String>,
    /// CA certificate (PEM) to check the broker's TLS certificate (needs the `tls`
    /// feature: `cargo build --features autopark-cli/tls`).
    #[arg(long)]
    tls_ca: Option<PathBuf>,
    /// Serve the live page (the lot, the car, its plans, the net's marking, the spaces as
    /// the sensors report them) over HTTP here: PORT (on 127.0.0.1) or IP:PORT. Routes
    /// `GET /`, `/state` (JSON), `/events` (server-sent events); nothing else.
    #[arg(long, value_name = "ADDR")]
    http: Option<String>,
    /// Seed (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Controller FLL file (default: the scenario's, else the shipped unoptimised one).
    #[arg(long)]
    controller: Option<PathBuf>,
    #[command(flatten)]
    plant: crate::common::PlantArgs,
}

/// `run.json` of a live run: the run's record, and what the link saw.
#[derive(Serialize)]
struct LiveRun<'a> {
    #[serde(flatten)]
    run: &'a RunRecord,
    live: LiveRecord,
}

/// The live part of `run.json`.
#[derive(Serialize)]
struct LiveRecord {
    broker: String,
    lot: String,
    speed: f64,
    counters: Counters,
    /// Arrival of a sensor's change to the publication of the re-plan it caused, ms.
    replan_latency_ms: Vec<f64>,
    /// Occupancy the sensors gave before the start (space id: occupied).
    initial_reports: std::collections::BTreeMap<String, bool>,
}

/// `mqtt://HOST:PORT` into host, port and whether TLS is asked for.
pub fn parse_broker(url: &str) -> Result<(String, u16, bool)> {
    let (tls, rest) = if let Some(r) = url.strip_prefix("mqtt://") {
        (false, r)
    } else if let Some(r) = url.strip_prefix("mqtts://") {
        (true, r)
    } else {
        bail!("--broker `{url}`: must start with mqtt:// or mqtts://");
    };
    let (host, port) = match rest.rsplit_once(':') {
        Some((h, p)) => {
            let port = p
                .parse::<u16>()
                .ok()
                .filter(|&p| p > 0)
                .with_context(|| format!("--broker `{url}`: port `{p}` must be 1-65535"))?;
            (h, port)
        }
        None => (rest, if tls { 8883 } else { 1883 }),
    };
    if host.is_empty() || host.contains('/') {
        bail!("--broker `{url}`: expected mqtt://HOST:PORT");
    }
    Ok((host.to_string(), port, tls))
}

/// The client's options from the arguments.
pub fn mqtt_options(
    broker: &str,
    client_id: &str,
    username: Option<&str>,
    tls_ca: Option<&std::path::Path>,
) -> Result<rumqttc::MqttOptions> {
    let (host, port, tls) = parse_broker(broker)?;
    let mut o = rumqttc::MqttOptions::new(client_id, host, port);
    o.set_keep_alive(Duration::from_secs(5));
    o.set_clean_session(true);
    // Larger than the 4 KiB payload bound, so an oversized message is read, refused and
    // counted instead of closing the connection; our own plans echo back too.
    o.set_max_packet_size(1 << 20, 1 << 20);
    if let Some(user) = username {
        let pass = std::env::var("AUTOPARK_MQTT_PASSWORD").unwrap_or_default();
        o.set_credentials(user, pass);
    }
    match (tls, tls_ca) {
        (false, None) => {}
        (false, Some(_)) => bail!("--tls-ca: the broker must be given as mqtts://HOST:PORT"),
        (true, None) => bail!("--broker mqtts://...: give the broker's CA with --tls-ca FILE"),
        (true, Some(ca)) => set_tls(&mut o, ca)?,
    }
    Ok(o)
}

#[cfg(feature = "tls")]
fn set_tls(o: &mut rumqttc::MqttOptions, ca: &std::path::Path) -> Result<()> {
    let pem = std::fs::read(ca).with_context(|| format!("--tls-ca: reading {}", ca.display()))?;
    // Said here, naming the file, rather than as a connection error later.
    if !pem.windows(27).any(|w| w == b"-----BEGIN CERTIFICATE-----") {
        bail!(
            "--tls-ca {}: no PEM certificate (-----BEGIN CERTIFICATE-----) in it",
            ca.display()
        );
    }
    o.set_transport(rumqttc::Transport::tls(pem, None, None));
    Ok(())
}

#[cfg(not(feature = "tls"))]
fn set_tls(_: &mut rumqttc::MqttOptions, ca: &std::path::Path) -> Result<()> {
    bail!(
        "--tls-ca {}: this autopark was built without TLS; build it with `--features autopark-cli/tls`",
        ca.display()
    )
}

/// Connects, waiting for the subscription, with `retry` attempts in all.
pub fn connect(link: &Link, broker: &str, retry: u32) -> Result<()> {
    let (m, cv) = &**link.shared();
    let mut g = m.lock().unwrap_or_else(|p| p.into_inner());
    let t0 = Instant::now();
    while !g.subscribed {
        if g.counters.connect_errors >= u64::from(retry.max(1)) {
            let why = g.last_error.clone().unwrap_or_default();
            bail!(
                "cannot reach the broker at {broker} after {} attempt(s): {why} (give --retry N to try N times with backoff)",
                g.counters.connect_errors
            );
        }
        if t0.elapsed() > Duration::from_secs(10) * retry.max(1) {
            bail!(
                "no answer from the broker at {broker} within {:?}",
                t0.elapsed()
            );
        }
        g = cv
            .wait_timeout(g, Duration::from_millis(100))
            .unwrap_or_else(|p| p.into_inner())
            .0;
    }
    Ok(())
}

/// `autopark serve`.
pub fn run(args: Args) -> Result<()> {
    if !(args.speed.is_finite() && args.speed > 0.0 && args.speed <= MAX_SPEED) {
        bail!("--speed {}: must be in (0, {MAX_SPEED}]", args.speed);
    }
    if let Some(t) = args.ttl_s {
        if !(t.is_finite() && t > 0.0) {
            bail!("--ttl-s {t}: must be finite and > 0");
        }
    }
    if !(args.link_timeout_s.is_finite() && args.link_timeout_s > 0.0) {
        bail!(
            "--link-timeout-s {}: must be finite and > 0",
            args.link_timeout_s
        );
    }
    let mut sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    if !sc.cars.is_empty() {
        bail!(
            "{}: serve drives one car; scenarios with [[cars]] are not served yet",
            args.scenario.display()
        );
    }
    if let Some(s) = args.seed {
        sc.seed = s;
    }
    args.plant.apply(&mut sc)?;
    if !args.events {
        sc.events.clear();
    }
    let mut ctrl = crate::files::controller(args.controller.as_deref(), Some(&sc))?;
    if sc.lot.is_empty() || sc.lot.contains(['/', '+', '#', '\0']) {
        bail!(
            "{}: lot `{}` (the scenario's `lot`, else its `name`) must be a non-empty MQTT topic level without / + #",
            args.scenario.display(),
            sc.lot
        );
    }
    let topics = Topics {
        lot: sc.lot.clone(),
        spaces: sc.spaces.iter().map(|s| s.id.clone()).collect(),
    };
    let client_id = format!("autopark-serve-{}", std::process::id());
    let opts = mqtt_options(
        &args.broker,
        &client_id,
        args.username.as_deref(),
        args.tls_ca.as_deref(),
    )?;
    let http = args
        .http
        .as_deref()
        .map(crate::live_http::parse_addr)
        .transpose()?;
    let link = Link::start(opts, topics.clone());
    let mut lot = crate::report::lot_json(&sc);
    lot["lot"] = json!(sc.lot);
    let view = LiveView::new(lot, link.shared().clone());
    if let Some(addr) = http {
        let bound = crate::live_http::start(addr, view.clone())?;
        eprintln!("serve: live page on http://{bound}/ (GET /, /state, /events)");
    }
    connect(&link, &args.broker, args.retry)?;
    std::thread::sleep(Duration::from_millis(args.settle_ms));
    // The retained reports known before the start set the lot the net is built on.
    let mut initial = std::collections::BTreeMap::new();
    {
        let mut g = lock(link.shared());
        g.changes.clear();
        for (id, k) in &g.spaces {
            if let Some(space) = sc.spaces.iter_mut().find(|s| &s.id == id) {
                space.occupied = k.state != SpaceState::Free;
                initial.insert(id.clone(), space.occupied);
            }
        }
    }
    let mut source = autopark::kernel::routes::KernelRoutes::new(&sc)
        .with_context(|| format!("building the Petri net kernel of {}", sc.name))?;
    let mut sim = SimOptions::from_scenario(&sc);
    sim.guard = !args.plant.no_guard;
    let feed_opts = FeedOptions {
        speed: args.speed,
        ttl: args.ttl_s.map(Duration::from_secs_f64),
        link_timeout: Duration::from_secs_f64(args.link_timeout_s),
    };
    let mut feed = MqttFeed::new(&link, &topics, feed_opts, view);
    eprintln!(
        "serve: lot {} on {} at speed {}, {} retained report(s) before the start",
        sc.lot,
        args.broker,
        args.speed,
        initial.len()
    );
    let record = simulate_live(&sc, &mut ctrl, &mut source, &sim, &mut feed);
    let outcome = serde_json::to_value(record.outcome)?;
    feed.publish_status(
        outcome.as_str().unwrap_or("done"),
        json!({
            "t": record.steps.last().map_or(0.0, |s| s.t),
            "space": record.space,
            "replans": record.replans,
            "reason": record.reason,
            "collisions": record.collisions,
        }),
    );
    let latency = std::mem::take(&mut feed.replan_latency_ms);
    drop(feed);
    crate::run::print_outcome(&record);
    let counters = lock(link.shared()).counters.clone();
    if let Some(out) = &args.out {
        let live = LiveRun {
            run: &record,
            live: LiveRecord {
                broker: args.broker.clone(),
                lot: sc.lot.clone(),
                speed: args.speed,
                counters,
                replan_latency_ms: latency,
                initial_reports: initial,
            },
        };
        crate::run::write_outputs(&sc, &record, &serde_json::to_string_pretty(&live)?, out)?;
        println!(
            "wrote       {}/run.json, trajectory.csv, report.html",
            out.display()
        );
    }
    if !args.exit_when_done {
        eprintln!(
            "serve: the run is over; status kept on the broker and the live page (interrupt to stop)"
        );
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    }
    if http.is_some() {
        // The pages' streams send the end (the last pose, the outcome) before the
        // server goes with the process.
        std::thread::sleep(crate::live_http::LAST_WORD);
    }
    link.close(Duration::from_secs(2));
    Ok(())
}
