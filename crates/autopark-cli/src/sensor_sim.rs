//! `autopark sensor-sim`: the sensors of a lot on the broker. It publishes every
//! space's occupancy (retained), then seeded random arrivals and departures
//! (`autopark::sim::sensor_schedule`) on the lot's topics, in real time scaled by
//! `--speed`.

use crate::live_link::{lock, Link};
use crate::live_topics::Topics;
use anyhow::{bail, Context, Result};
use autopark::sim::sensor_schedule::{sensor_schedule, Traffic};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `autopark sensor-sim`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML): its spaces and their occupancy at the start.
    scenario: PathBuf,
    /// The broker: mqtt://HOST:PORT (or mqtts://HOST:PORT with --tls-ca).
    #[arg(long)]
    broker: String,
    /// Seed of the arrivals and departures.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Mean changes per minute over the lot (0: only the start).
    #[arg(long, default_value_t = 2.0)]
    changes_per_min: f64,
    /// Share of the changes that are arrivals.
    #[arg(long, default_value_t = 0.5)]
    arrival_share: f64,
    /// How long to publish, simulated s.
    #[arg(long, default_value_t = 600.0)]
    duration_s: f64,
    /// Simulated seconds per wall second (as `serve --speed`).
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    /// Print the schedule and publish nothing.
    #[arg(long)]
    dry_run: bool,
    /// Broker user name (password from AUTOPARK_MQTT_PASSWORD).
    #[arg(long)]
    username: Option<String>,
    /// CA certificate (PEM) of the broker's TLS (needs the `tls` feature).
    #[arg(long)]
    tls_ca: Option<PathBuf>,
}

/// `autopark sensor-sim`.
pub fn run(args: Args) -> Result<()> {
    if !(args.changes_per_min.is_finite() && (0.0..=600.0).contains(&args.changes_per_min)) {
        bail!(
            "--changes-per-min {}: must be in [0, 600]",
            args.changes_per_min
        );
    }
    if !(args.arrival_share.is_finite() && (0.0..=1.0).contains(&args.arrival_share)) {
        bail!("--arrival-share {}: must be in [0, 1]", args.arrival_share);
    }
    if !(args.duration_s.is_finite() && args.duration_s >= 0.0 && args.duration_s <= 86_400.0) {
        bail!("--duration-s {}: must be in [0, 86400]", args.duration_s);
    }
    if !(args.speed.is_finite() && args.speed > 0.0 && args.speed <= 1000.0) {
        bail!("--speed {}: must be in (0, 1000]", args.speed);
    }
    let sc = crate::files::scenario(&args.scenario)
        .with_context(|| format!("loading {}", args.scenario.display()))?;
    let traffic = Traffic {
        changes_per_min: args.changes_per_min,
        arrival_share: args.arrival_share,
        duration_s: args.duration_s,
    };
    let schedule = sensor_schedule(&sc, &traffic, args.seed);
    let topics = Topics {
        lot: sc.lot.clone(),
        spaces: sc.spaces.iter().map(|s| s.id.clone()).collect(),
    };
    if args.dry_run {
        for r in &schedule {
            println!(
                "{:.3} {} {}",
                r.t_s,
                topics.space(&r.space),
                u8::from(r.occupied)
            );
        }
        return Ok(());
    }
    let id = format!("autopark-sensors-{}", std::process::id());
    let opts = crate::serve::mqtt_options(
        &args.broker,
        &id,
        args.username.as_deref(),
        args.tls_ca.as_deref(),
    )?;
    let link = Link::start(opts, topics.clone());
    crate::serve::connect(&link, &args.broker, 1)?;
    let t0 = Instant::now();
    for r in &schedule {
        let due = t0 + Duration::from_secs_f64(r.t_s / args.speed);
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        let payload = if r.occupied { "1" } else { "0" };
        link.publish(&topics.space(&r.space), payload.as_bytes().to_vec(), true);
        println!("{:.3} {} {payload}", r.t_s, topics.space(&r.space));
    }
    let c = lock(link.shared()).counters.clone();
    link.close(Duration::from_secs(2));
    eprintln!(
        "sensor-sim: {} reports published ({} dropped) on lot {}",
        c.published, c.publish_dropped, sc.lot
    );
    Ok(())
}
