//! The PNML reader: a pass over the XML events collects raw places, transitions
//! and arcs with their lines, then `build` checks them and makes the net, so
//! arcs may name nodes that come after them.

use std::collections::{HashMap, HashSet};

use quick_xml::escape::resolve_predefined_entity;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::{PnmlError, CORE_TYPE, PTNET_TYPE, TOOL_NAME};
use crate::net::{Net, PlaceId, TransitionId};

/// Byte offset to 1-based line number.
struct Lines {
    newlines: Vec<usize>,
}

impl Lines {
    fn new(text: &str) -> Self {
        Lines {
            newlines: text
                .bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i)
                .collect(),
        }
    }
    fn line(&self, offset: u64) -> usize {
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        self.newlines.partition_point(|&nl| nl < offset) + 1
    }
}

/// A number read from a `<text>`, with where it was.
#[derive(Debug, Clone)]
struct RawText {
    text: String,
    line: usize,
}

#[derive(Debug, Default)]
struct RawPlace {
    id: String,
    name: Option<String>,
    initial: Option<RawText>,
    capacity: Option<RawText>,
    line: usize,
}

#[derive(Debug, Default)]
struct RawTransition {
    id: String,
    name: Option<String>,
    line: usize,
}

#[derive(Debug, Default)]
struct RawArc {
    id: String,
    source: String,
    target: String,
    inscription: Option<RawText>,
    line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Owner {
    Net,
    Place(usize),
    Transition(usize),
    Arc(usize),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Field {
    Name,
    InitialMarking,
    Inscription,
    Capacity,
}

struct Parser<'a> {
    lines: Lines,
    reader: Reader<&'a [u8]>,
    stack: Vec<String>,
    net_seen: bool,
    net_id: Option<String>,
    net_name: Option<String>,
    places: Vec<RawPlace>,
    transitions: Vec<RawTransition>,
    arcs: Vec<RawArc>,
    ids: HashMap<String, usize>,
    /// The net / place / transition / arc elements we are inside, with the
    /// stack depth of each; the last one owns the fields being read.
    owners: Vec<(Owner, usize)>,
    /// Depth of our own `<toolspecific>` inside a place, if inside one.
    our_tool: Option<usize>,
    /// The field whose `<text>` (or `<capacity>`) we are collecting.
    collecting: Option<(Field, RawText)>,
}

fn parse_number(element: &'static str, owner: &str, raw: &RawText) -> Result<u32, PnmlError> {
    let value = raw.text.trim();
    let err = |reason| PnmlError::InvalidNumber {
        element,
        owner: owner.to_string(),
        value: value.to_string(),
        reason,
        line: raw.line,
    };
    if value.is_empty() {
        return Err(err("empty, expected a non-negative integer"));
    }
    if value.starts_with('-')
        && value
            .get(1..)
            .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit()))
    {
        return Err(err("negative"));
    }
    if !value.bytes().all(|b| b.is_ascii_digit()) {
        return Err(err("not a non-negative integer"));
    }
    value
        .parse::<u32>()
        .map_err(|_| err("too large (above 4294967295)"))
}

impl<'a> Parser<'a> {
    fn new(xml: &'a str) -> Self {
        Parser {
            lines: Lines::new(xml),
            reader: Reader::from_str(xml),
            stack: Vec::new(),
            net_seen: false,
            net_id: None,
            net_name: None,
            places: Vec::new(),
            transitions: Vec::new(),
            arcs: Vec::new(),
            ids: HashMap::new(),
            owners: Vec::new(),
            our_tool: None,
            collecting: None,
        }
    }

    fn xml_error(&self, message: String) -> PnmlError {
        PnmlError::Xml {
            line: self.lines.line(self.reader.error_position()),
            message,
        }
    }

    fn attr(&self, e: &BytesStart<'_>, name: &[u8]) -> Result<Option<String>, PnmlError> {
        for a in e.attributes() {
            let a = a.map_err(|err| self.xml_error(err.to_string()))?;
            if a.key.local_name().as_ref() == name {
                let v = a
                    .decode_and_unescape_value(self.reader.decoder())
                    .map_err(|err| self.xml_error(err.to_string()))?;
                return Ok(Some(v.into_owned()));
            }
        }
        Ok(None)
    }

    fn required_id(
        &self,
        e: &BytesStart<'_>,
        element: &'static str,
        attribute: &'static str,
        line: usize,
    ) -> Result<String, PnmlError> {
        match self.attr(e, attribute.as_bytes())? {
            Some(v) if !v.is_empty() => Ok(v),
            _ => Err(PnmlError::MissingAttribute {
                element,
                attribute,
                line,
            }),
        }
    }

    fn claim(&mut self, element: &'static str, id: &str, line: usize) -> Result<(), PnmlError> {
        if let Some(&first_line) = self.ids.get(id) {
            return Err(PnmlError::DuplicateId {
                element,
                id: id.to_string(),
                line,
                first_line,
            });
        }
        self.ids.insert(id.to_string(), line);
        Ok(())
    }

    fn owner(&self) -> Option<(Owner, usize)> {
        self.owners.last().copied()
    }

    /// Nodes are direct children of `<net>` or of a `<page>` in it; elsewhere
    /// (e.g. pm4py's `<finalmarkings><marking><place idref>`) the same names mean
    /// something else and are ignored.
    fn at_node_level(&self) -> bool {
        self.net_seen
            && self.owner().is_some_and(|(o, _)| o == Owner::Net)
            && matches!(self.stack.last().map(String::as_str), Some("net" | "page"))
    }

    fn start(&mut self, e: &BytesStart<'_>, line: usize) -> Result<(), PnmlError> {
        let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        let depth = self.stack.len();
        match name.as_str() {
            "net" => {
                if self.net_seen {
                    return Err(PnmlError::MultipleNets { line });
                }
                self.net_seen = true;
                let id = self.required_id(e, "net", "id", line)?;
                if let Some(t) = self.attr(e, b"type")? {
                    let t = t.trim();
                    if t != PTNET_TYPE && t != CORE_TYPE {
                        return Err(PnmlError::UnsupportedNetType {
                            net_type: t.to_string(),
                            line,
                        });
                    }
                }
                self.net_id = Some(id);
                self.owners.push((Owner::Net, depth));
            }
            "place" if self.at_node_level() => {
                let id = self.required_id(e, "place", "id", line)?;
                self.claim("place", &id, line)?;
                self.places.push(RawPlace {
                    id,
                    line,
                    ..RawPlace::default()
                });
                self.owners
                    .push((Owner::Place(self.places.len() - 1), depth));
            }
            "transition" if self.at_node_level() => {
                let id = self.required_id(e, "transition", "id", line)?;
                self.claim("transition", &id, line)?;
                self.transitions.push(RawTransition {
                    id,
                    line,
                    ..RawTransition::default()
                });
                self.owners
                    .push((Owner::Transition(self.transitions.len() - 1), depth));
            }
            "arc" if self.at_node_level() => {
                let id = self.required_id(e, "arc", "id", line)?;
                let source = self.required_id(e, "arc", "source", line)?;
                let target = self.required_id(e, "arc", "target", line)?;
                self.claim("arc", &id, line)?;
                self.arcs.push(RawArc {
                    id,
                    source,
                    target,
                    line,
                    ..RawArc::default()
                });
                self.owners.push((Owner::Arc(self.arcs.len() - 1), depth));
            }
            "toolspecific" => {
                if let Some((Owner::Place(_), d)) = self.owner() {
                    if depth == d + 1 && self.attr(e, b"tool")?.as_deref() == Some(TOOL_NAME) {
                        self.our_tool = Some(depth);
                    }
                }
            }
            "capacity" => {
                if let (Some(t), Some((Owner::Place(_), _))) = (self.our_tool, self.owner()) {
                    if depth == t + 1 {
                        self.collecting = Some((
                            Field::Capacity,
                            RawText {
                                text: String::new(),
                                line,
                            },
                        ));
                    }
                }
            }
            "text" => {
                if let Some((owner, d)) = self.owner() {
                    // <owner><field><text>: the field is the direct child of the owner.
                    if depth == d + 2 {
                        let field = match (owner, self.stack.last().map(String::as_str)) {
                            (_, Some("name")) => Some(Field::Name),
                            (Owner::Place(_), Some("initialMarking")) => {
                                Some(Field::InitialMarking)
                            }
                            (Owner::Arc(_), Some("inscription")) => Some(Field::Inscription),
                            _ => None,
                        };
                        if let Some(f) = field {
                            self.collecting = Some((
                                f,
                                RawText {
                                    text: String::new(),
                                    line,
                                },
                            ));
                        }
                    }
                }
            }
            _ => {}
        }
        self.stack.push(name);
        Ok(())
    }

    fn end(&mut self) {
        let Some(name) = self.stack.pop() else { return };
        let depth = self.stack.len();
        if (name == "text" || name == "capacity") && self.collecting.is_some() {
            if let (Some((field, raw)), Some((owner, _))) = (self.collecting.take(), self.owner()) {
                match (field, owner) {
                    (Field::Name, Owner::Net) => self.net_name = Some(raw.text.trim().to_string()),
                    (Field::Name, Owner::Place(i)) => {
                        if let Some(p) = self.places.get_mut(i) {
                            p.name = Some(raw.text.trim().to_string());
                        }
                    }
                    (Field::Name, Owner::Transition(i)) => {
                        if let Some(t) = self.transitions.get_mut(i) {
                            t.name = Some(raw.text.trim().to_string());
                        }
                    }
                    (Field::InitialMarking, Owner::Place(i)) => {
                        if let Some(p) = self.places.get_mut(i) {
                            p.initial = Some(raw);
                        }
                    }
                    (Field::Capacity, Owner::Place(i)) => {
                        if let Some(p) = self.places.get_mut(i) {
                            p.capacity = Some(raw);
                        }
                    }
                    (Field::Inscription, Owner::Arc(i)) => {
                        if let Some(a) = self.arcs.get_mut(i) {
                            a.inscription = Some(raw);
                        }
                    }
                    _ => {}
                }
            }
        }
        if self.our_tool == Some(depth) {
            self.our_tool = None;
        }
        if self.owner().is_some_and(|(_, d)| d == depth) {
            self.owners.pop();
        }
    }

    fn push_text(&mut self, s: &str) {
        if let Some((_, raw)) = self.collecting.as_mut() {
            raw.text.push_str(s);
        }
    }

    fn run(mut self) -> Result<Net, PnmlError> {
        loop {
            let pos = self.reader.buffer_position();
            let line = self.lines.line(pos);
            let event = self
                .reader
                .read_event()
                .map_err(|e| self.xml_error(e.to_string()))?;
            match event {
                Event::Start(e) => self.start(&e, line)?,
                Event::Empty(e) => {
                    self.start(&e, line)?;
                    self.end();
                }
                Event::End(_) => self.end(),
                Event::Text(t) => {
                    let s = t
                        .decode()
                        .map_err(|e| self.xml_error(e.to_string()))?
                        .into_owned();
                    if self.stack.is_empty() && !s.trim().is_empty() {
                        return Err(PnmlError::Xml {
                            line,
                            message: "text outside the root element".to_string(),
                        });
                    }
                    self.push_text(&s);
                }
                Event::CData(t) => {
                    let s = t
                        .decode()
                        .map_err(|e| self.xml_error(e.to_string()))?
                        .into_owned();
                    self.push_text(&s);
                }
                Event::GeneralRef(r) => {
                    let resolved = if r.is_char_ref() {
                        r.resolve_char_ref()
                            .map_err(|e| self.xml_error(e.to_string()))?
                            .map(String::from)
                    } else {
                        let name = r.decode().map_err(|e| self.xml_error(e.to_string()))?;
                        resolve_predefined_entity(&name).map(str::to_string)
                    };
                    match resolved {
                        Some(s) => self.push_text(&s),
                        None => {
                            return Err(PnmlError::Xml {
                                line,
                                message: "unknown entity reference".to_string(),
                            })
                        }
                    }
                }
                Event::Eof => {
                    if let Some(open) = self.stack.last() {
                        return Err(PnmlError::Xml {
                            line,
                            message: format!("document ends inside <{open}>"),
                        });
                    }
                    if !self.net_seen {
                        return Err(PnmlError::NoNet { line });
                    }
                    break;
                }
                Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            }
        }
        self.build()
    }

    fn build(self) -> Result<Net, PnmlError> {
        let mut net = Net::new();
        if let Some(id) = &self.net_id {
            net.set_id(id.clone());
        }
        net.set_name(self.net_name.clone());
        let mut kinds: HashMap<&str, Kind> = HashMap::new();
        for p in &self.places {
            let initial = match &p.initial {
                Some(raw) => parse_number("initialMarking", &p.id, raw)?,
                None => 0,
            };
            let capacity = match &p.capacity {
                Some(raw) => Some(parse_number("capacity", &p.id, raw)?),
                None => None,
            };
            let pid = net
                .add_place(&p.id, initial)
                .map_err(|_| PnmlError::DuplicateId {
                    element: "place",
                    id: p.id.clone(),
                    line: p.line,
                    first_line: p.line,
                })?;
            if let Some(name) = p.name.as_ref().filter(|n| **n != p.id) {
                let _ = net.set_place_name(pid, name.clone());
            }
            if let Some(cap) = capacity {
                net.set_place_capacity(pid, Some(cap)).map_err(|_| {
                    PnmlError::InitialExceedsCapacity {
                        place: p.id.clone(),
                        tokens: initial,
                        capacity: cap,
                        line: p.line,
                    }
                })?;
            }
            kinds.insert(&p.id, Kind::Place(pid));
        }
        for t in &self.transitions {
            let tid = net
                .add_transition(&t.id)
                .map_err(|_| PnmlError::DuplicateId {
                    element: "transition",
                    id: t.id.clone(),
                    line: t.line,
                    first_line: t.line,
                })?;
            if let Some(name) = t.name.as_ref().filter(|n| **n != t.id) {
                let _ = net.set_transition_name(tid, name.clone());
            }
            kinds.insert(&t.id, Kind::Transition(tid));
        }
        let mut seen_pairs: HashSet<(&str, &str)> = HashSet::new();
        for a in &self.arcs {
            let source =
                kinds
                    .get(a.source.as_str())
                    .copied()
                    .ok_or_else(|| PnmlError::UnknownNode {
                        arc: a.id.clone(),
                        end: "source",
                        node: a.source.clone(),
                        line: a.line,
                    })?;
            let target =
                kinds
                    .get(a.target.as_str())
                    .copied()
                    .ok_or_else(|| PnmlError::UnknownNode {
                        arc: a.id.clone(),
                        end: "target",
                        node: a.target.clone(),
                        line: a.line,
                    })?;
            let weight = match &a.inscription {
                Some(raw) => {
                    let w = parse_number("inscription", &a.id, raw)?;
                    if w == 0 {
                        return Err(PnmlError::ZeroWeight {
                            arc: a.id.clone(),
                            line: raw.line,
                        });
                    }
                    w
                }
                None => 1,
            };
            if !seen_pairs.insert((a.source.as_str(), a.target.as_str())) {
                return Err(PnmlError::DuplicateArc {
                    arc: a.id.clone(),
                    source_id: a.source.clone(),
                    target_id: a.target.clone(),
                    line: a.line,
                });
            }
            let same = |kind| PnmlError::ArcSameKind {
                arc: a.id.clone(),
                kind,
                source_id: a.source.clone(),
                target_id: a.target.clone(),
                line: a.line,
            };
            let result = match (source, target) {
                (Kind::Place(p), Kind::Transition(t)) => net.add_arc_in(p, t, weight),
                (Kind::Transition(t), Kind::Place(p)) => net.add_arc_out(t, p, weight),
                (Kind::Place(_), Kind::Place(_)) => return Err(same("place")),
                (Kind::Transition(_), Kind::Transition(_)) => return Err(same("transition")),
            };
            result.map_err(|_| PnmlError::DuplicateArc {
                arc: a.id.clone(),
                source_id: a.source.clone(),
                target_id: a.target.clone(),
                line: a.line,
            })?;
        }
        Ok(net)
    }
}

#[derive(Debug, Clone, Copy)]
enum Kind {
    Place(PlaceId),
    Transition(TransitionId),
}

impl Net {
    /// Read a P/T net from PNML text. Names equal to their id are treated as
    /// absent (export writes the id as the name of unnamed nodes, for tools that
    /// label by name).
    ///
    /// ```
    /// use petri::{Net, PnmlError};
    /// let err = Net::from_pnml("<pnml>\n<net id=\"n\">\n<place/>\n</net></pnml>").unwrap_err();
    /// assert_eq!(err, PnmlError::MissingAttribute { element: "place", attribute: "id", line: 3 });
    /// ```
    pub fn from_pnml(xml: &str) -> Result<Net, PnmlError> {
        Parser::new(xml).run()
    }
}
