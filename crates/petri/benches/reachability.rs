//! Reachability of a net shaped like a parking-lot net: a 3 x 120 grid of aisle
//! regions joined by forward / backward / lateral transitions, one car token,
//! and 40 spaces each with RFP_k, Free_k (1 token), PG_k and park_k.

use criterion::{criterion_group, criterion_main, Criterion};
use petri::Net;

const ROWS: usize = 3;
const COLS: usize = 120;
const SPACES: usize = 40;

fn lot_net() -> Result<Net, petri::NetError> {
    let mut net = Net::new();
    let mut cell = Vec::with_capacity(ROWS * COLS);
    for r in 0..ROWS {
        for c in 0..COLS {
            let start = u32::from(r == ROWS - 1 && c == 0);
            cell.push(net.add_place(&format!("c{r}_{c}"), start)?);
        }
    }
    let at = |r: usize, c: usize| cell.get(r * COLS + c).copied();
    let link = |net: &mut Net, name: String, a, b| -> Result<(), petri::NetError> {
        let t = net.add_transition(&name)?;
        net.add_arc_in(a, t, 1)?;
        net.add_arc_out(t, b, 1)
    };
    for r in 0..ROWS {
        for c in 0..COLS {
            let Some(here) = at(r, c) else { continue };
            // forward / backward along the row
            if let Some(next) = (c + 1 < COLS).then(|| at(r, c + 1)).flatten() {
                link(&mut net, format!("fwd{r}_{c}"), here, next)?;
                link(&mut net, format!("bwd{r}_{c}"), next, here)?;
            }
            // lateral shifts: one row and one column together
            for (dr, name) in [(1isize, "dn"), (-1, "up")] {
                let r2 = r as isize + dr;
                if r2 < 0 || r2 >= ROWS as isize || c + 1 >= COLS {
                    continue;
                }
                if let Some(diag) = at(r2 as usize, c + 1) {
                    link(&mut net, format!("{name}f{r}_{c}"), here, diag)?;
                    link(&mut net, format!("{name}b{r}_{c}"), diag, here)?;
                }
            }
        }
    }
    for k in 0..SPACES {
        let rfp = net.add_place(&format!("RFP_{k}"), 0)?;
        let free = net.add_place(&format!("Free_{k}"), 1)?;
        let pg = net.add_place(&format!("PG_{k}"), 0)?;
        let c = 1 + 3 * k;
        if let Some(entry) = at(0, c) {
            link(&mut net, format!("enter_{k}"), entry, rfp)?;
            link(&mut net, format!("leave_{k}"), rfp, entry)?;
        }
        let park = net.add_transition(&format!("park_{k}"))?;
        net.add_arc_in(rfp, park, 1)?;
        net.add_arc_in(free, park, 1)?;
        net.add_arc_out(park, pg, 1)?;
    }
    Ok(net)
}

fn bench(c: &mut Criterion) {
    if let Ok(net) = lot_net() {
        if let Ok(g) = net.reachability(&net.initial_marking(), 100_000) {
            eprintln!(
                "lot net: {} places, {} transitions; graph: {} markings, {} edges, complete: {}",
                net.place_count(),
                net.transition_count(),
                g.len(),
                g.edges().len(),
                g.is_complete()
            );
        }
    }
    c.bench_function("lot_net_build_and_reachability", |b| {
        b.iter(|| {
            let net = lot_net().ok()?;
            let g = net.reachability(&net.initial_marking(), 100_000).ok()?;
            Some(g.len())
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
