//! The PNML writer.

use std::collections::HashSet;

use quick_xml::escape::escape;

use super::{PTNET_TYPE, TOOL_NAME};
use crate::net::{ArcDirection, Net};

impl Net {
    /// Write the net as PNML (P/T net type of the 2009 grammar, one page), with
    /// its initial marking. Every node gets a `<name>` (its id when it has none),
    /// and every arc an explicit `<inscription>`, so tools such as pm4py label
    /// transitions and read weights without relying on defaults.
    pub fn to_pnml(&self) -> String {
        let mut taken: HashSet<String> = self
            .places()
            .map(|(_, p)| p.id().to_string())
            .chain(self.transitions().map(|(_, t)| t.id().to_string()))
            .collect();
        let mut fresh = |base: String| {
            let mut id = base;
            while taken.contains(&id) {
                id.push('_');
            }
            taken.insert(id.clone());
            id
        };
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        s.push_str("<pnml xmlns=\"http://www.pnml.org/version-2009/grammar/pnml\">\n");
        s.push_str(&format!(
            "  <net id=\"{}\" type=\"{}\">\n",
            escape(self.id()),
            PTNET_TYPE
        ));
        if let Some(name) = self.name() {
            s.push_str(&format!(
                "    <name>\n      <text>{}</text>\n    </name>\n",
                escape(name)
            ));
        }
        let page = fresh("page0".to_string());
        s.push_str(&format!("    <page id=\"{}\">\n", escape(&page)));
        for (_, p) in self.places() {
            s.push_str(&format!("      <place id=\"{}\">\n", escape(p.id())));
            s.push_str(&format!(
                "        <name>\n          <text>{}</text>\n        </name>\n",
                escape(p.label())
            ));
            if p.initial_tokens() > 0 {
                s.push_str(&format!(
                    "        <initialMarking>\n          <text>{}</text>\n        </initialMarking>\n",
                    p.initial_tokens()
                ));
            }
            if let Some(cap) = p.capacity() {
                s.push_str(&format!(
                    "        <toolspecific tool=\"{TOOL_NAME}\" version=\"0.1\">\n          <capacity>{cap}</capacity>\n        </toolspecific>\n"
                ));
            }
            s.push_str("      </place>\n");
        }
        for (_, t) in self.transitions() {
            s.push_str(&format!("      <transition id=\"{}\">\n", escape(t.id())));
            s.push_str(&format!(
                "        <name>\n          <text>{}</text>\n        </name>\n",
                escape(t.label())
            ));
            s.push_str("      </transition>\n");
        }
        for (k, arc) in self.arcs().into_iter().enumerate() {
            let (Some(p), Some(t)) = (self.place(arc.place), self.transition(arc.transition))
            else {
                continue;
            };
            let (source, target) = match arc.direction {
                ArcDirection::Input => (p.id(), t.id()),
                ArcDirection::Output => (t.id(), p.id()),
            };
            let id = fresh(format!("arc{k}"));
            s.push_str(&format!(
                "      <arc id=\"{}\" source=\"{}\" target=\"{}\">\n        <inscription>\n          <text>{}</text>\n        </inscription>\n      </arc>\n",
                escape(&id),
                escape(source),
                escape(target),
                arc.weight
            ));
        }
        s.push_str("    </page>\n  </net>\n</pnml>\n");
        s
    }
}
