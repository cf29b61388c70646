//! The live lot's topics, and what an incoming message may do: the one place that
//! decides whether a message changes a space, is ignored, or is refused.
//!
//! | topic | payload | direction |
//! |---|---|---|
//! | `autopark/LOT/space/ID/occupied` | `1` / `0` (or `{"occupied":1,"seq":N}`), retained | in |
//! | `autopark/LOT/car/ID/pose` | JSON pose, every 0.1 s simulated | out |
//! | `autopark/LOT/car/ID/plan` | JSON plan, on every (re-)plan | out |
//! | `autopark/LOT/car/ID/status` | JSON outcome, re-plans, reason, counters; retained | out |

use autopark::model::lot_state::SpaceState;
use serde::Serialize;
use std::collections::BTreeSet;

/// Largest payload accepted, bytes: a sensor says `1` or `0`; anything over 4 KiB is
/// refused and counted (issue #17).
pub const MAX_PAYLOAD_BYTES: usize = 4096;

/// The id of the one car `serve` drives.
pub const CAR_ID: &str = "ego";

/// The topics of one lot.
#[derive(Debug, Clone)]
pub struct Topics {
    /// The lot (the scenario's name).
    pub lot: String,
    /// The lot's space ids.
    pub spaces: BTreeSet<String>,
}

/// What an incoming message is.
#[derive(Debug, Clone, PartialEq)]
pub enum Incoming {
    /// A report of a known space of our lot.
    Report {
        /// Space id.
        space: String,
        /// What the sensor says (`Occupied` or `Free`).
        state: SpaceState,
        /// The sensor's sequence number, if it sends one.
        seq: Option<u64>,
    },
    /// On one of our car's output topics (our own publication or someone else's).
    OutputTopic,
    /// Refused, and why.
    Refused(Refusal),
}

/// Why a message was refused. Each kind is counted and logged once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Refusal {
    /// Payload over [`MAX_PAYLOAD_BYTES`].
    Oversized,
    /// Payload not `1`, `0` or the JSON form.
    Malformed,
    /// A space id the lot does not have.
    UnknownSpace,
    /// Another lot's topic.
    OtherLot,
    /// A topic of our lot that is no sensor's.
    UnknownTopic,
}

impl Refusal {
    /// The rule a refused message broke, for the one log line of its kind.
    pub fn rule(self) -> &'static str {
        match self {
            Refusal::Oversized => "payload over 4096 bytes",
            Refusal::Malformed => "payload must be 1, 0 or {\"occupied\":1|0,\"seq\":N}",
            Refusal::UnknownSpace => "no such space in this lot",
            Refusal::OtherLot => "another lot's topic: a message may only change its own lot",
            Refusal::UnknownTopic => "not a sensor topic (autopark/LOT/space/ID/occupied)",
        }
    }
}

impl Topics {
    /// Topic of one of the car's outputs (`pose`, `plan`, `status`).
    pub fn car(&self, what: &str) -> String {
        format!("autopark/{}/car/{CAR_ID}/{what}", self.lot)
    }

    /// Topic of a space's sensor.
    pub fn space(&self, id: &str) -> String {
        format!("autopark/{}/space/{id}/occupied", self.lot)
    }

    /// What a message on `topic` with `payload` is.
    pub fn classify(&self, topic: &str, payload: &[u8]) -> Incoming {
        let parts: Vec<&str> = topic.split('/').collect();
        if parts.first() != Some(&"autopark") {
            return Incoming::Refused(Refusal::UnknownTopic);
        }
        if parts.get(1) != Some(&self.lot.as_str()) {
            return Incoming::Refused(Refusal::OtherLot);
        }
        if parts.get(2) == Some(&"car") {
            return Incoming::OutputTopic;
        }
        let [_, _, "space", id, "occupied"] = parts.as_slice() else {
            return Incoming::Refused(Refusal::UnknownTopic);
        };
        if payload.len() > MAX_PAYLOAD_BYTES {
            return Incoming::Refused(Refusal::Oversized);
        }
        if !self.spaces.contains(*id) {
            return Incoming::Refused(Refusal::UnknownSpace);
        }
        match parse_payload(payload) {
            Some((state, seq)) => Incoming::Report {
                space: id.to_string(),
                state,
                seq,
            },
            None => Incoming::Refused(Refusal::Malformed),
        }
    }
}

/// `1` / `0` (surrounding white space allowed), or `{"occupied": 1|0|true|false,
/// "seq": N}`.
fn parse_payload(payload: &[u8]) -> Option<(SpaceState, Option<u64>)> {
    let text = std::str::from_utf8(payload).ok()?.trim();
    let state = |v: &serde_json::Value| match v {
        serde_json::Value::Bool(true) => Some(SpaceState::Occupied),
        serde_json::Value::Bool(false) => Some(SpaceState::Free),
        serde_json::Value::Number(n) if n.as_u64() == Some(1) => Some(SpaceState::Occupied),
        serde_json::Value::Number(n) if n.as_u64() == Some(0) => Some(SpaceState::Free),
        _ => None,
    };
    match text {
        "1" => Some((SpaceState::Occupied, None)),
        "0" => Some((SpaceState::Free, None)),
        _ if text.starts_with('{') => {
            let v: serde_json::Value = serde_json::from_str(text).ok()?;
            let obj = v.as_object()?;
            if obj.keys().any(|k| k != "occupied" && k != "seq") {
                return None;
            }
            let s = state(obj.get("occupied")?)?;
            let seq = match obj.get("seq") {
                None => None,
                Some(n) => Some(n.as_u64()?),
            };
            Some((s, seq))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn topics() -> Topics {
        Topics {
            lot: "paper-lot".into(),
            spaces: ["S1", "S5"].iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn a_sensor_report_of_a_known_space_is_accepted() {
        let t = topics();
        let r = t.classify("autopark/paper-lot/space/S5/occupied", b"1");
        assert_eq!(
            r,
            Incoming::Report {
                space: "S5".into(),
                state: SpaceState::Occupied,
                seq: None
            }
        );
        let r = t.classify(
            "autopark/paper-lot/space/S1/occupied",
            br#"{"occupied":false,"seq":7}"#,
        );
        assert_eq!(
            r,
            Incoming::Report {
                space: "S1".into(),
                state: SpaceState::Free,
                seq: Some(7)
            }
        );
    }

    #[test]
    fn everything_else_is_refused_with_its_kind() {
        let t = topics();
        let refused = |topic: &str, p: &[u8]| match t.classify(topic, p) {
            Incoming::Refused(r) => Some(r),
            _ => None,
        };
        let big = vec![b'1'; MAX_PAYLOAD_BYTES + 1];
        let s5 = "autopark/paper-lot/space/S5/occupied";
        assert_eq!(refused(s5, &big), Some(Refusal::Oversized));
        for bad in [
            &b"2"[..],
            b"",
            b"yes",
            b"{\"occupied\":2}",
            b"{\"x\":1}",
            b"\xff",
        ] {
            assert_eq!(refused(s5, bad), Some(Refusal::Malformed), "{bad:?}");
        }
        let s9 = "autopark/paper-lot/space/S9/occupied";
        assert_eq!(refused(s9, b"1"), Some(Refusal::UnknownSpace));
        let other = "autopark/other-lot/space/S5/occupied";
        assert_eq!(refused(other, b"1"), Some(Refusal::OtherLot));
        let odd = "autopark/paper-lot/space/S5/occupied/x";
        assert_eq!(refused(odd, b"1"), Some(Refusal::UnknownTopic));
        assert_eq!(
            t.classify("autopark/paper-lot/car/ego/plan", b"{}"),
            Incoming::OutputTopic
        );
    }
}
