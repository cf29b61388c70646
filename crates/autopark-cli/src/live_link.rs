//! The link to the broker: one thread drives the MQTT client (`rumqttc`), classifies
//! every incoming message (`live_topics.rs`) and keeps what the sensors said, the link's
//! state and the counters in [`Shared`], which the run's feed reads (`live_feed.rs`).
//!
//! Why a thread of its own: the client makes progress only while its connection is
//! polled, and the simulator sleeps on its clock between steps; the thread also
//! reconnects (with backoff) when the broker goes away.

use crate::live_topics::{Incoming, Refusal, Topics};
use autopark::model::lot_state::SpaceState;
use autopark::sim::SpaceChange;
use rumqttc::{Client, Event, MqttOptions, Packet, QoS, RecvTimeoutError};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::hash::{Hash, Hasher};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Our own publications remembered to recognise their echo (we subscribe to
/// `autopark/#` to count writes to other lots and to our outputs): at most this many.
const MAX_ECHOES: usize = 4096;

/// Messages and faults of a live run, as `run.json` (`live`) and the status topic give
/// them.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Counters {
    /// Messages received (our own echoes not counted).
    pub received: u64,
    /// Reports that changed a space.
    pub applied: u64,
    /// Reports that repeated a space's state (ignored; a retained message delivered
    /// again after a reconnect is one).
    pub duplicate: u64,
    /// Reports whose `seq` was not above the space's last (ignored).
    pub out_of_order: u64,
    /// Spaces whose last report grew older than the time to live (now unknown).
    pub expired: u64,
    /// Refused: payload over 4 KiB.
    pub oversized: u64,
    /// Refused: payload not `1`, `0` or the JSON form.
    pub malformed: u64,
    /// Refused: a space the lot does not have.
    pub unknown_space: u64,
    /// Refused: another lot's topics.
    pub other_lot: u64,
    /// Refused: a topic of our lot that is no sensor's.
    pub unknown_topic: u64,
    /// Refused: someone else's message on our car's output topics.
    pub output_topic: u64,
    /// Times the link to the broker was lost during the run.
    pub link_losses: u64,
    /// Times the car stopped to wait for the link.
    pub link_stops: u64,
    /// Failed attempts to connect (at the start and after a loss).
    pub connect_errors: u64,
    /// Messages published.
    pub published: u64,
    /// Publications dropped because the client's queue was full (link down).
    pub publish_dropped: u64,
}

impl Counters {
    /// The counters of faults and messages received (what the status reports changes
    /// of), without the publications.
    pub fn faults(&self) -> Counters {
        Counters {
            published: 0,
            publish_dropped: 0,
            ..self.clone()
        }
    }

    fn refusal(&mut self, r: Refusal) -> &mut u64 {
        match r {
            Refusal::Oversized => &mut self.oversized,
            Refusal::Malformed => &mut self.malformed,
            Refusal::UnknownSpace => &mut self.unknown_space,
            Refusal::OtherLot => &mut self.other_lot,
            Refusal::UnknownTopic => &mut self.unknown_topic,
        }
    }
}

/// The last report of a space.
#[derive(Debug, Clone)]
pub struct Known {
    /// What it said (or `Unknown` once expired).
    pub state: SpaceState,
    /// Its sequence number, if the sensor sends them.
    pub seq: Option<u64>,
    /// When it arrived.
    pub seen: Instant,
}

/// What the link thread and the run share.
#[derive(Debug, Default)]
pub struct Shared {
    /// Counters.
    pub counters: Counters,
    /// Connected (and subscribed) now.
    pub link_up: bool,
    /// A subscription was acknowledged at least once.
    pub subscribed: bool,
    /// The last connection error.
    pub last_error: Option<String>,
    /// Changes not yet taken by the run, at most one per space (the latest), with the
    /// arrival of the first one not taken.
    pub changes: Vec<(SpaceChange, Instant)>,
    /// The last report of every space reported.
    pub spaces: BTreeMap<String, Known>,
    /// Hashes of our recent publications.
    echoes: VecDeque<u64>,
    /// Kinds of fault already logged (each is logged once).
    logged: BTreeSet<&'static str>,
}

impl Shared {
    /// Logs `what` on standard error the first time it happens.
    pub fn log_once(&mut self, kind: &'static str, what: impl FnOnce() -> String) {
        if self.logged.insert(kind) {
            eprintln!("serve: {} (further ones counted, not logged)", what());
        }
    }

    /// Records a new state for `space`, coalesced with one not yet taken.
    pub fn push_change(&mut self, space: &str, state: SpaceState, at: Instant) {
        let change = SpaceChange {
            space: space.to_string(),
            state,
        };
        match self.changes.iter_mut().find(|(c, _)| c.space == space) {
            Some(slot) => slot.0 = change,
            None => self.changes.push((change, at)),
        }
    }
}

/// The shared state with the condition variable that wakes the run when it changes.
pub type SharedLink = Arc<(Mutex<Shared>, Condvar)>;

/// Locks the shared state (a thread that panicked while holding it left plain counters,
/// still meaningful).
pub fn lock(s: &SharedLink) -> MutexGuard<'_, Shared> {
    s.0.lock().unwrap_or_else(|p| p.into_inner())
}

fn echo_hash(topic: &str, payload: &[u8]) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    topic.hash(&mut h);
    payload.hash(&mut h);
    h.finish()
}

/// The client side of the link: publishes, and stops the thread.
pub struct Link {
    client: Client,
    shared: SharedLink,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Link {
    /// Connects with `opts` (the thread keeps reconnecting) for the lot's `topics`.
    pub fn start(opts: MqttOptions, topics: Topics) -> Link {
        let (client, mut conn) = Client::new(opts, 1024);
        let shared: SharedLink = Arc::new((Mutex::new(Shared::default()), Condvar::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (c, s, st) = (client.clone(), shared.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let mut backoff = Duration::from_millis(250);
            let mut closing = false;
            while !st.load(Ordering::Relaxed) {
                match conn.recv_timeout(Duration::from_millis(100)) {
                    Err(RecvTimeoutError::Timeout) if closing => break,
                    Err(RecvTimeoutError::Timeout) => {}
                    Err(RecvTimeoutError::Disconnected) => break,
                    Ok(Err(_)) if closing => break,
                    Ok(Ok(rumqttc::Event::Outgoing(rumqttc::Outgoing::Disconnect))) => {
                        // Our own disconnect (`close`): polled on until the socket has
                        // written what was queued before it (then it closes), no
                        // reconnection.
                        lock(&s).link_up = false;
                        closing = true;
                    }
                    Ok(Ok(ev)) => {
                        backoff = Duration::from_millis(250);
                        on_event(&c, &s, &topics, ev);
                    }
                    Ok(Err(e)) => {
                        {
                            let mut g = lock(&s);
                            if g.link_up {
                                g.counters.link_losses += 1;
                                g.log_once("link-lost", || format!("lost the broker: {e}"));
                            } else {
                                g.counters.connect_errors += 1;
                            }
                            g.link_up = false;
                            g.last_error = Some(e.to_string());
                            s.1.notify_all();
                        }
                        if st.load(Ordering::Relaxed) {
                            break;
                        }
                        std::thread::sleep(backoff);
                        backoff = (backoff * 2).min(Duration::from_secs(2));
                    }
                }
            }
        });
        Link {
            client,
            shared,
            stop,
            thread: Some(thread),
        }
    }

    /// The state shared with the thread.
    pub fn shared(&self) -> &SharedLink {
        &self.shared
    }

    /// Publishes (QoS 0) without blocking: counted, or counted as dropped.
    pub fn publish(&self, topic: &str, payload: Vec<u8>, retain: bool) {
        let hash = echo_hash(topic, &payload);
        // Remembered before it goes out: its echo may come back before `try_publish`
        // returns.
        {
            let mut g = lock(&self.shared);
            if g.echoes.len() >= MAX_ECHOES {
                g.echoes.pop_front();
            }
            g.echoes.push_back(hash);
        }
        let sent = self
            .client
            .try_publish(topic, QoS::AtMostOnce, retain, payload)
            .is_ok();
        let mut g = lock(&self.shared);
        if sent {
            g.counters.published += 1;
        } else {
            g.counters.publish_dropped += 1;
            if let Some(k) = g.echoes.iter().rposition(|&e| e == hash) {
                g.echoes.remove(k);
            }
        }
    }

    /// Publishes the last messages, disconnects and ends the thread (waiting at most
    /// `grace` for the queue to drain).
    pub fn close(mut self, grace: Duration) {
        let t0 = Instant::now();
        // The queue drains while the thread polls; then the disconnect goes out.
        let _ = self.client.try_disconnect();
        while t0.elapsed() < grace && self.thread.as_ref().is_some_and(|t| !t.is_finished()) {
            std::thread::sleep(Duration::from_millis(10));
        }
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// One event of the connection.
fn on_event(client: &Client, s: &SharedLink, topics: &Topics, ev: Event) {
    match ev {
        Event::Incoming(Packet::ConnAck(_)) => {
            // A clean session each time: subscribe again after every (re)connection.
            let _ = client.try_subscribe("autopark/#", QoS::AtMostOnce);
        }
        Event::Incoming(Packet::SubAck(_)) => {
            let mut g = lock(s);
            g.link_up = true;
            g.subscribed = true;
            s.1.notify_all();
        }
        Event::Incoming(Packet::Publish(p)) => {
            on_publish(s, topics, &p.topic, &p.payload, p.retain)
        }
        _ => {}
    }
}

/// One incoming message.
fn on_publish(s: &SharedLink, topics: &Topics, topic: &str, payload: &[u8], retained: bool) {
    let now = Instant::now();
    let mut g = lock(s);
    let kind = topics.classify(topic, payload);
    if kind == Incoming::OutputTopic {
        let h = echo_hash(topic, payload);
        if let Some(k) = g.echoes.iter().position(|&e| e == h) {
            g.echoes.remove(k);
            return;
        }
        if retained {
            // Left by an earlier run of ours (the status is retained): not a write.
            return;
        }
    }
    g.counters.received += 1;
    match kind {
        Incoming::OutputTopic => {
            g.counters.output_topic += 1;
            g.log_once("output-topic", || {
                format!("refused a message on our output topic {topic}: outputs are never read")
            });
        }
        Incoming::Refused(r) => {
            *g.counters.refusal(r) += 1;
            let shown: String = topic.chars().take(120).collect();
            g.log_once(refusal_kind(r), || {
                format!("refused a message on {shown}: {}", r.rule())
            });
        }
        Incoming::Report { space, state, seq } => {
            let last = g.spaces.get(&space).cloned();
            if let (Some(new), Some(old)) = (seq, last.as_ref().and_then(|k| k.seq)) {
                if new <= old {
                    g.counters.out_of_order += 1;
                    g.log_once("out-of-order", || {
                        format!("ignored {space} seq {new}: not after seq {old}")
                    });
                    return;
                }
            }
            let same = last.as_ref().is_some_and(|k| k.state == state);
            g.spaces.insert(
                space.clone(),
                Known {
                    state,
                    seq: seq.or(last.and_then(|k| k.seq)),
                    seen: now,
                },
            );
            if same {
                g.counters.duplicate += 1;
                g.log_once("duplicate", || {
                    format!("ignored a repeated report of {space} (refreshed its age)")
                });
                return;
            }
            g.counters.applied += 1;
            g.push_change(&space, state, now);
            s.1.notify_all();
        }
    }
}

fn refusal_kind(r: Refusal) -> &'static str {
    match r {
        Refusal::Oversized => "oversized",
        Refusal::Malformed => "malformed",
        Refusal::UnknownSpace => "unknown-space",
        Refusal::OtherLot => "other-lot",
        Refusal::UnknownTopic => "unknown-topic",
    }
}
