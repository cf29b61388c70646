//! Graphviz DOT export of a net with a marking drawn on it.

use crate::marking::Marking;
use crate::net::{ArcDirection, Net};

/// Escape a string for a double-quoted DOT id or label.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            _ => out.push(c),
        }
    }
    out
}

impl Net {
    /// Graphviz DOT of the net in `marking`: places as circles labelled with their
    /// name and token count, transitions as boxes, arcs labelled with their weight
    /// when it is above 1. Nodes and arcs are written in creation order, so the
    /// text is deterministic.
    ///
    /// ```
    /// use petri::Net;
    /// let mut net = Net::new();
    /// let p = net.add_place("p", 2)?;
    /// let t = net.add_transition("t")?;
    /// net.add_arc_in(p, t, 3)?;
    /// let dot = net.to_dot(&net.initial_marking());
    /// assert!(dot.contains("\"p\" [shape=circle, label=\"p\\n2\"]"));
    /// assert!(dot.contains("\"p\" -> \"t\" [label=\"3\"]"));
    /// # Ok::<(), petri::NetError>(())
    /// ```
    pub fn to_dot(&self, marking: &Marking) -> String {
        let mut s = format!(
            "digraph \"{}\" {{\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n",
            escape(self.id())
        );
        for (pid, p) in self.places() {
            s.push_str(&format!(
                "  \"{}\" [shape=circle, label=\"{}\\n{}\"];\n",
                escape(p.id()),
                escape(p.label()),
                marking.tokens(pid)
            ));
        }
        for (_, t) in self.transitions() {
            s.push_str(&format!(
                "  \"{}\" [shape=box, label=\"{}\"];\n",
                escape(t.id()),
                escape(t.label())
            ));
        }
        for arc in self.arcs() {
            let (Some(p), Some(t)) = (self.place(arc.place), self.transition(arc.transition))
            else {
                continue;
            };
            let (from, to) = match arc.direction {
                ArcDirection::Input => (p.id(), t.id()),
                ArcDirection::Output => (t.id(), p.id()),
            };
            if arc.weight > 1 {
                s.push_str(&format!(
                    "  \"{}\" -> \"{}\" [label=\"{}\"];\n",
                    escape(from),
                    escape(to),
                    arc.weight
                ));
            } else {
                s.push_str(&format!("  \"{}\" -> \"{}\";\n", escape(from), escape(to)));
            }
        }
        s.push_str("}\n");
        s
    }
}
