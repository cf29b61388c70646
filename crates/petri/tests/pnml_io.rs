//! PNML round trip and one typed error per kind of malformed input.

mod common;

use common::{producer_consumer, two_transition_net};
use petri::{Net, PnmlError};

fn same_structure(a: &Net, b: &Net) {
    assert_eq!(a.place_count(), b.place_count());
    assert_eq!(a.transition_count(), b.transition_count());
    for ((_, pa), (_, pb)) in a.places().zip(b.places()) {
        assert_eq!(pa, pb);
    }
    for ((_, ta), (_, tb)) in a.transitions().zip(b.transitions()) {
        assert_eq!(ta.id(), tb.id());
        assert_eq!(ta.name(), tb.name());
    }
    assert_eq!(a.pre_matrix(), b.pre_matrix());
    assert_eq!(a.post_matrix(), b.post_matrix());
    assert_eq!(a.initial_marking(), b.initial_marking());
}

#[test]
fn export_then_import_round_trips() {
    let (mut net, [p1, _, _], [t1, _]) = two_transition_net();
    net.set_place_name(p1, "Start & <go>").unwrap();
    net.set_transition_name(t1, "take \"two\"").unwrap();
    net.set_name(Some("demo".into()));
    let xml = net.to_pnml();
    assert!(xml.contains("type=\"http://www.pnml.org/version-2009/grammar/ptnet\""));
    assert!(xml.contains("<initialMarking>\n          <text>2</text>"));
    assert!(xml.contains("<text>Start &amp; &lt;go&gt;</text>"));
    let back = Net::from_pnml(&xml).unwrap();
    same_structure(&net, &back);
    assert_eq!(back.name(), Some("demo"));
    assert_eq!(back.place(p1).unwrap().name(), Some("Start & <go>"));
    // The exported text is stable: exporting the re-imported net gives it again.
    assert_eq!(back.to_pnml(), xml);

    let pc = producer_consumer();
    let back = Net::from_pnml(&pc.to_pnml()).unwrap();
    same_structure(&pc, &back);
    let buffer = back.place_id("buffer").unwrap();
    assert_eq!(back.place(buffer).unwrap().capacity(), Some(2));
}

#[test]
fn imports_a_hand_written_document_with_pages_and_defaults() {
    let xml = r#"<?xml version="1.0"?>
<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">
  <net id="n1" type="http://www.pnml.org/version-2009/grammar/ptnet">
    <page id="pg">
      <place id="a"><name><text>A</text><graphics><offset x="0" y="0"/></graphics></name>
        <initialMarking><text> 3 </text></initialMarking></place>
      <page id="inner">
        <transition id="t"/>
      </page>
      <place id="b"/>
      <arc id="x" source="a" target="t"><inscription><text>2</text></inscription></arc>
      <arc id="y" source="t" target="b"/>
    </page>
  </net>
</pnml>"#;
    let net = Net::from_pnml(xml).unwrap();
    assert_eq!(net.id(), "n1");
    let a = net.place_id("a").unwrap();
    let b = net.place_id("b").unwrap();
    let t = net.transition_id("t").unwrap();
    assert_eq!(net.place(a).unwrap().name(), Some("A"));
    assert_eq!(net.initial_marking().as_slice(), &[3, 0]);
    assert_eq!(net.pre_weight(a, t), 2);
    assert_eq!(net.post_weight(b, t), 1); // no inscription: weight 1
}

#[test]
fn imports_pm4py_style_output_ignoring_final_markings() {
    // The shape pm4py 2.7 writes: core-model type, arcs without inscription, an
    // invisible-transition <toolspecific>, and a <finalmarkings> block whose
    // <place idref> elements are not places.
    let xml = r#"<?xml version='1.0' encoding='UTF-8'?>
<pnml>
  <net id="n" type="http://www.pnml.org/version-2009/grammar/pnmlcoremodel">
    <name><text>n</text></name>
    <page id="n0">
      <place id="a"><name><text>a</text></name>
        <initialMarking><text>1</text></initialMarking></place>
      <place id="b"><name><text>b</text></name></place>
      <transition id="t"><name><text>t</text></name>
        <toolspecific tool="ProM" version="6.4" activity="$invisible$"/></transition>
      <arc id="1" source="a" target="t"/>
      <arc id="2" source="t" target="b"><inscription><text>3</text></inscription></arc>
    </page>
    <finalmarkings><marking><place idref="b"><text>1</text></place></marking></finalmarkings>
  </net>
</pnml>"#;
    let net = Net::from_pnml(xml).unwrap();
    assert_eq!(net.place_count(), 2);
    assert_eq!(net.transition_count(), 1);
    let t = net.transition_id("t").unwrap();
    assert_eq!(net.post_weight(net.place_id("b").unwrap(), t), 3);
    assert_eq!(net.initial_marking().as_slice(), &[1, 0]);
    // Names equal to ids are not kept as separate names.
    assert_eq!(net.transition(t).unwrap().name(), None);
}

fn doc(body: &str) -> String {
    // Line 1: <pnml>, line 2: <net>, body starts on line 3.
    format!(
        "<pnml>\n<net id=\"n\" type=\"http://www.pnml.org/version-2009/grammar/ptnet\"><page id=\"pg\">\n{body}\n</page></net>\n</pnml>\n"
    )
}

#[test]
fn not_xml() {
    let err =
        Net::from_pnml("<pnml>\n<net id=\"n\">\n<place id=\"p\">\n</net>\n</pnml>").unwrap_err();
    // The </net> on line 4 closes a <place>.
    assert!(matches!(err, PnmlError::Xml { line: 4, .. }), "{err:?}");
    let err = Net::from_pnml("this is not xml").unwrap_err();
    assert!(matches!(err, PnmlError::Xml { line: 1, .. }), "{err:?}");
    let err = Net::from_pnml("<pnml>\n<net id=\"n\">\n").unwrap_err();
    assert!(matches!(err, PnmlError::Xml { .. }), "{err:?}");
    assert_eq!(
        Net::from_pnml("<pnml>\n</pnml>").unwrap_err(),
        PnmlError::NoNet { line: 2 }
    );
}

#[test]
fn missing_ids() {
    let err = Net::from_pnml(&doc("<place id=\"p\"/>\n<transition>\n</transition>")).unwrap_err();
    assert_eq!(
        err,
        PnmlError::MissingAttribute {
            element: "transition",
            attribute: "id",
            line: 4
        }
    );
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/>\n<transition id=\"t\"/>\n<arc id=\"a\" target=\"t\"/>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        PnmlError::MissingAttribute {
            element: "arc",
            attribute: "source",
            line: 5
        }
    );
    let err = Net::from_pnml(&doc("<place id=\"\"/>")).unwrap_err();
    assert_eq!(
        err,
        PnmlError::MissingAttribute {
            element: "place",
            attribute: "id",
            line: 3
        }
    );
}

#[test]
fn arc_to_unknown_node() {
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/>\n\n<arc id=\"a\" source=\"p\" target=\"ghost\"/>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        PnmlError::UnknownNode {
            arc: "a".into(),
            end: "target",
            node: "ghost".into(),
            line: 5
        }
    );
}

#[test]
fn negative_and_non_numeric_numbers() {
    let err = Net::from_pnml(&doc(
        "<place id=\"p\">\n<initialMarking>\n<text>-1</text></initialMarking></place>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        PnmlError::InvalidNumber {
            element: "initialMarking",
            owner: "p".into(),
            value: "-1".into(),
            reason: "negative",
            line: 5
        }
    );
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/><transition id=\"t\"/>\n<arc id=\"a\" source=\"p\" target=\"t\">\n<inscription><text>two</text></inscription></arc>",
    ))
    .unwrap_err();
    assert!(
        matches!(&err, PnmlError::InvalidNumber { element: "inscription", value, line: 5, .. } if value == "two"),
        "{err:?}"
    );
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/><transition id=\"t\"/>\n<arc id=\"a\" source=\"p\" target=\"t\"><inscription><text>0</text></inscription></arc>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        PnmlError::ZeroWeight {
            arc: "a".into(),
            line: 4
        }
    );
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"><initialMarking><text>1.5</text></initialMarking></place>",
    ))
    .unwrap_err();
    assert!(
        matches!(err, PnmlError::InvalidNumber { line: 3, .. }),
        "{err:?}"
    );
}

#[test]
fn duplicate_ids() {
    let err = Net::from_pnml(&doc("<place id=\"x\"/>\n<transition id=\"x\"/>")).unwrap_err();
    assert_eq!(
        err,
        PnmlError::DuplicateId {
            element: "transition",
            id: "x".into(),
            line: 4,
            first_line: 3
        }
    );
}

#[test]
fn arc_between_two_places() {
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/>\n<place id=\"q\"/>\n<arc id=\"a\" source=\"p\" target=\"q\"/>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        PnmlError::ArcSameKind {
            arc: "a".into(),
            kind: "place",
            source_id: "p".into(),
            target_id: "q".into(),
            line: 5
        }
    );
}

#[test]
fn duplicate_arc_and_foreign_net_type() {
    let err = Net::from_pnml(&doc(
        "<place id=\"p\"/><transition id=\"t\"/>\n<arc id=\"a\" source=\"p\" target=\"t\"/>\n<arc id=\"b\" source=\"p\" target=\"t\"/>",
    ))
    .unwrap_err();
    assert!(
        matches!(&err, PnmlError::DuplicateArc { arc, line: 5, .. } if arc == "b"),
        "{err:?}"
    );
    let err = Net::from_pnml("<pnml>\n<net id=\"n\" type=\"http://www.pnml.org/version-2009/grammar/symmetricnet\"/>\n</pnml>").unwrap_err();
    assert!(
        matches!(err, PnmlError::UnsupportedNetType { line: 2, .. }),
        "{err:?}"
    );
    let err = Net::from_pnml("<pnml>\n<net id=\"n\"/>\n<net id=\"m\"/>\n</pnml>").unwrap_err();
    assert_eq!(err, PnmlError::MultipleNets { line: 3 });
}
