//! Structural analysis of a PNML net, printed as JSON for the cross-check script
//! (`scripts/crosscheck-petri-structure.py`): P- and T-invariants, minimal
//! siphons and traps, Commoner's condition and the bounded deadlock search.
//!
//! `cargo run -p petri --example structure -- FILE.pnml [MAX_MARKINGS]`
//! `cargo run -p petri --example structure -- --dump DIR` writes the nets of
//! `tests/structural_analysis.rs` into DIR as `<name>.pnml`.

use std::error::Error;

use petri::{Net, PlaceId};
use serde_json::{json, Value};

#[path = "../tests/common/mod.rs"]
mod common;

/// Bound on markings of the deadlock search unless one is given.
const MAX_MARKINGS: usize = 200_000;

fn place_ids(net: &Net, set: &[PlaceId]) -> Vec<String> {
    set.iter()
        .filter_map(|&p| net.place(p).map(|pl| pl.id().to_string()))
        .collect()
}

fn report(net: &Net, max_markings: usize) -> Result<Value, Box<dyn Error>> {
    let p_inv = net.p_invariants()?;
    let t_inv = net.t_invariants()?;
    let siphons = net.minimal_siphons();
    let traps = net.minimal_traps();
    let commoner = net.commoner();
    let complemented = net.with_complementary_places()?.commoner();
    let deadlock = net.deadlock_report(max_markings)?;
    let sets = |f: &petri::Finding<Vec<Vec<PlaceId>>>| -> Vec<Vec<String>> {
        f.value.iter().map(|s| place_ids(net, s)).collect()
    };
    Ok(json!({
        "places": net.places().map(|(_, p)| p.id().to_string()).collect::<Vec<_>>(),
        "transitions": net.transitions().map(|(_, t)| t.id().to_string()).collect::<Vec<_>>(),
        "p_invariants": p_inv.iter().map(|y| y.weights().to_vec()).collect::<Vec<_>>(),
        "t_invariants": t_inv.iter().map(|x| x.weights().to_vec()).collect::<Vec<_>>(),
        "structurally_bounded": net.is_covered_by_p_invariants()?,
        "consistent": net.is_covered_by_t_invariants()?,
        "minimal_siphons": sets(&siphons),
        "siphons_exact": siphons.exact,
        "minimal_traps": sets(&traps),
        "traps_exact": traps.exact,
        "ordinary": commoner.ordinary,
        "free_choice": commoner.free_choice,
        "extended_free_choice": commoner.extended_free_choice,
        "commoner": {
            "holds": commoner.holds,
            "counterexample": commoner.counterexample.as_deref().map(|s| place_ids(net, s)),
            "verdict": format!("{:?}", commoner.verdict),
            "is_proof": commoner.is_proof,
            "reason": commoner.reason,
        },
        "commoner_complemented": {
            "holds": complemented.holds,
            "verdict": format!("{:?}", complemented.verdict),
        },
        "deadlock": {
            "has_deadlock": deadlock.has_deadlock(),
            "text": deadlock.to_string(),
            "report": serde_json::to_value(&deadlock)?,
        },
    }))
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [flag, dir] if flag == "--dump" => {
            std::fs::create_dir_all(dir)?;
            for (name, net) in common::structural_nets() {
                let path = std::path::Path::new(dir).join(format!("{name}.pnml"));
                std::fs::write(&path, net.to_pnml())?;
                println!("{}", path.display());
            }
            Ok(())
        }
        [file, rest @ ..] if rest.len() <= 1 => {
            let max_markings = match rest.first() {
                Some(n) => n.parse().map_err(|e| format!("MAX_MARKINGS '{n}': {e}"))?,
                None => MAX_MARKINGS,
            };
            let xml =
                std::fs::read_to_string(file).map_err(|e| format!("cannot read {file}: {e}"))?;
            let net = Net::from_pnml(&xml).map_err(|e| format!("{file}: {e}"))?;
            println!(
                "{}",
                serde_json::to_string_pretty(&report(&net, max_markings)?)?
            );
            Ok(())
        }
        _ => Err("usage: structure FILE.pnml [MAX_MARKINGS] | structure --dump DIR".into()),
    }
}
