//! PNML (ISO/IEC 15909-2) import and export of place/transition nets.
//!
//! Supported: `<pnml><net type=".../ptnet">` with places (`<name>`,
//! `<initialMarking>`), transitions (`<name>`) and arcs (`<inscription>`), on one
//! or several (nested) pages, which are flattened. Graphics and foreign
//! `<toolspecific>` blocks are ignored. Place capacities, which the P/T grammar
//! lacks, travel in a `<toolspecific tool="autopark-petri">` block that other
//! tools skip.

mod read;
mod write;

use thiserror::Error;

/// The P/T net type of the 2009 grammar, written on export.
pub const PTNET_TYPE: &str = "http://www.pnml.org/version-2009/grammar/ptnet";
/// The core-model type (no inscriptions in theory; pm4py writes it), accepted on import.
pub const CORE_TYPE: &str = "http://www.pnml.org/version-2009/grammar/pnmlcoremodel";
/// `tool` of the `<toolspecific>` block carrying place capacities.
pub const TOOL_NAME: &str = "autopark-petri";

/// Why a PNML document could not be read as a P/T net. Every variant names the
/// offending element and its 1-based line in the input.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PnmlError {
    /// The text is not well-formed XML.
    #[error("line {line}: not well-formed XML: {message}")]
    Xml {
        /// Line of the error.
        line: usize,
        /// What the XML parser reported.
        message: String,
    },
    /// No `<net>` element in the document.
    #[error("line {line}: no <net> element found")]
    NoNet {
        /// Last line of the document.
        line: usize,
    },
    /// More than one `<net>`: which one to load would be a guess.
    #[error("line {line}: a second <net> element; only one net per document is supported")]
    MultipleNets {
        /// Line of the second `<net>`.
        line: usize,
    },
    /// A net type other than P/T (e.g. a coloured or symmetric net).
    #[error("line {line}: <net> of type '{net_type}' is not a place/transition net")]
    UnsupportedNetType {
        /// The `type` attribute found.
        net_type: String,
        /// Line of the `<net>`.
        line: usize,
    },
    /// An element lacks a required attribute (or has it empty).
    #[error("line {line}: <{element}> has no '{attribute}' attribute")]
    MissingAttribute {
        /// Element name (`place`, `transition`, `arc`, `net`).
        element: &'static str,
        /// Attribute name (`id`, `source`, `target`).
        attribute: &'static str,
        /// Line of the element.
        line: usize,
    },
    /// Two objects with the same id (ids are unique across places, transitions and arcs).
    #[error("line {line}: <{element}> reuses id '{id}' (first used on line {first_line})")]
    DuplicateId {
        /// Element name of the second use.
        element: &'static str,
        /// The id.
        id: String,
        /// Line of the second use.
        line: usize,
        /// Line of the first use.
        first_line: usize,
    },
    /// An arc end that names no place or transition of the net.
    #[error(
        "line {line}: <arc id='{arc}'> {end} '{node}' is not a place or transition of the net"
    )]
    UnknownNode {
        /// Arc id.
        arc: String,
        /// `"source"` or `"target"`.
        end: &'static str,
        /// The id it names.
        node: String,
        /// Line of the arc.
        line: usize,
    },
    /// An arc between two places or two transitions.
    #[error("line {line}: <arc id='{arc}'> joins {kind} '{source_id}' to {kind} '{target_id}'; arcs must join a place and a transition")]
    ArcSameKind {
        /// Arc id.
        arc: String,
        /// `"place"` or `"transition"`.
        kind: &'static str,
        /// Source id.
        source_id: String,
        /// Target id.
        target_id: String,
        /// Line of the arc.
        line: usize,
    },
    /// A marking, inscription or capacity that is not a non-negative integer.
    #[error("line {line}: <{element}> of '{owner}' is '{value}': {reason}")]
    InvalidNumber {
        /// `initialMarking`, `inscription` or `capacity`.
        element: &'static str,
        /// Id of the place or arc it belongs to.
        owner: String,
        /// The text found.
        value: String,
        /// Why it was refused.
        reason: &'static str,
        /// Line of the `<text>` holding it.
        line: usize,
    },
    /// An arc inscription of 0.
    #[error("line {line}: <arc id='{arc}'> has weight 0 (weights must be >= 1)")]
    ZeroWeight {
        /// Arc id.
        arc: String,
        /// Line of the inscription.
        line: usize,
    },
    /// A second arc with the same source and target.
    #[error("line {line}: <arc id='{arc}'> duplicates an arc from '{source_id}' to '{target_id}'")]
    DuplicateArc {
        /// Arc id.
        arc: String,
        /// Source id.
        source_id: String,
        /// Target id.
        target_id: String,
        /// Line of the arc.
        line: usize,
    },
    /// An initial marking above the place's capacity.
    #[error("line {line}: <place id='{place}'> starts with {tokens} tokens, above its capacity {capacity}")]
    InitialExceedsCapacity {
        /// Place id.
        place: String,
        /// Initial tokens.
        tokens: u32,
        /// Capacity.
        capacity: u32,
        /// Line of the place.
        line: usize,
    },
}
