//! `autopark net`: the decision kernel's Petri net, exported, and its routes.

use anyhow::{bail, Context, Result};
use autopark::kernel::{Goal, Kernel, KernelError, LocalNet, LotRoute, MoveKind, Region, RouteSet};
use autopark::model::path::Gear;
use petri::{Marking, Net};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Arguments of `autopark net`.
#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML); not with --demo-case.
    scenario: Option<PathBuf>,
    /// The paper's demonstrative case instead: the local 3 x 3 net, car in P8.
    #[arg(long, conflicts_with = "scenario")]
    demo_case: bool,
    /// Output directory for net.pnml, net.dot, net.svg and routes.json.
    #[arg(long, default_value = "out/net")]
    out: PathBuf,
}

/// Builds the net, prints it and its routes, writes the files.
pub fn run(args: Args) -> Result<()> {
    let (net, marking, routes) = if args.demo_case {
        demo_case()?
    } else {
        let Some(path) = &args.scenario else {
            bail!("give a scenario file, or --demo-case for the paper's 3 x 3 example");
        };
        lot(path)?
    };
    write_outputs(&args.out, &net, &marking, &routes)
}

/// The paper's demonstrative case: P8 to PG through P5.
fn demo_case() -> Result<(Net, Marking, Vec<LotRoute>)> {
    let local = LocalNet::new().context("building the local 3 x 3 net")?;
    let p8 = Region::from_number(8).context("region P8")?;
    let m0 = local.marking(p8, true);
    let mut net = local.net().clone();
    for (p, _) in local.net().places() {
        net.set_initial_tokens(p, m0.tokens(p))
            .context("setting the demonstrative case's marking")?;
    }
    let graph = net
        .reachability(&m0, 1024)
        .context("reachability of the local net")?;
    let found = local
        .routes(&m0, Goal::Parked, 3)
        .context("routes of the local net")?;
    println!("demonstrative case (paper §3.2): local 3 x 3 net, car in P8, space free");
    println!(
        "places ({}): {}",
        net.place_count(),
        net.places()
            .map(|(_, p)| p.id())
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!("transitions: {}", net.transition_count());
    println!(
        "reachable markings: {} ({} firings){}",
        graph.len(),
        graph.edges().len(),
        if graph.is_complete() {
            ""
        } else {
            " (truncated)"
        }
    );
    println!("routes to PG ({}):", found.len());
    let mut routes = Vec::new();
    for r in &found {
        println!("  {}", r.describe());
        let mut transitions: Vec<String> = r
            .moves
            .iter()
            .filter_map(|m| net.transition(m.transition).map(|t| t.id().to_string()))
            .collect();
        let mut gears: Vec<Gear> = r.moves.iter().map(|m| m.gear).collect();
        let mut places: Vec<String> = r.regions.iter().map(|g| g.label()).collect();
        if r.parks {
            transitions.push("park".to_string());
            gears.push(Gear::Reverse);
            places.push("PG".to_string());
        }
        routes.push(LotRoute::with_gears(
            "demo".to_string(),
            transitions,
            places,
            gears,
            Vec::new(),
        ));
    }
    Ok((net, m0, routes))
}

/// The lot net of a scenario and the kernel's routes from the car's start.
fn lot(path: &Path) -> Result<(Net, Marking, Vec<LotRoute>)> {
    let sc = crate::files::scenario(path).with_context(|| format!("loading {}", path.display()))?;
    let kernel =
        Kernel::new(&sc).with_context(|| format!("building the lot net of {}", path.display()))?;
    let lot = kernel.lot();
    let net = lot.net();
    let grid = lot.grid();
    for g in &grid.aisles {
        let id = |k: usize| sc.aisles.get(k - 1).map_or("?", |a| a.id.as_str());
        let name = match (g.aisle, g.reverse_of) {
            (0, _) => "aisle".to_string(),
            (_, Some(of)) => format!("aisle {} driven the other way", id(of)),
            (k, None) => format!("aisle {}", id(k)),
        };
        println!(
            "{}: {name} {:.2} m x {:.2} m, {} rows x {} columns of {:.2} m x {:.2} m; {} free cells, {} blocked",
            path.display(),
            g.length_m,
            g.width_m,
            autopark::kernel::aisle::ROWS,
            g.cols,
            g.col_length_m,
            g.row_width_m,
            g.cells.len(),
            g.blocked.len()
        );
    }
    println!(
        "places ({}): {}",
        net.place_count(),
        net.places()
            .map(|(_, p)| p.id())
            .collect::<Vec<_>>()
            .join(" ")
    );
    let (moves, approaches, parks) = lot.transition_counts();
    println!(
        "transitions ({}): {moves} cell moves, {approaches} approaches, {parks} park",
        net.transition_count()
    );
    for t in lot.transitions() {
        let what = match t.step.kind {
            MoveKind::Move(k) => k.description(),
            MoveKind::Approach(k) => k.description(),
            MoveKind::Park => "park",
            MoveKind::Turn => "turn at a junction (line, arc, line)",
            MoveKind::Connect => "free-space connection (hybrid A*)",
        };
        println!(
            "  {:<22} {:<8} {:<26} end ({:.2}, {:.2})",
            t.id,
            format!("{:?}", t.step.gear).to_lowercase(),
            what,
            t.step.end.x,
            t.step.end.y
        );
    }
    for s in lot.spaces().iter().filter(|s| s.skipped.is_some()) {
        println!(
            "  {}: no approach: {}",
            s.id,
            s.skipped.as_deref().unwrap_or("")
        );
    }
    let marking = kernel.marking().clone();
    let routes = match kernel.routes() {
        Ok(set) => {
            print_route_set(&set);
            set.all_routes().into_iter().cloned().collect()
        }
        Err(e @ KernelError::NoFreeSpaceReachable { .. }) => {
            let graph = kernel.reachability().context("reachability")?;
            println!(
                "reachable markings: {} ({} firings)",
                graph.len(),
                graph.edges().len()
            );
            println!("{e}");
            Vec::new()
        }
        Err(e) => return Err(e).context("computing routes"),
    };
    Ok((net.clone(), marking, routes))
}

fn print_route_set(set: &RouteSet) {
    println!(
        "reachable markings: {} ({} firings){} (car in {})",
        set.markings,
        set.firings,
        if set.graph_complete {
            ""
        } else {
            " (truncated)"
        },
        set.from
    );
    for s in &set.spaces {
        let mut note = Vec::new();
        if s.cut_by_count {
            note.push(format!("{} found, showing {}", s.found, s.routes.len()));
        }
        if s.cut_by_length {
            note.push("length bound below shortest + extra".to_string());
        }
        if s.cut_by_enumeration {
            note.push("too many to enumerate: bound lowered".to_string());
        }
        println!(
            "{}: shortest {} firings; routes of at most {} firings{}",
            s.space,
            s.shortest_len,
            s.max_len,
            if note.is_empty() {
                String::new()
            } else {
                format!(" ({})", note.join("; "))
            }
        );
        for r in &s.routes {
            println!(
                "  [{} firings, {} gear runs] {}",
                r.len(),
                r.gear_changes,
                r.describe()
            );
        }
    }
    if !set.unreachable.is_empty() {
        println!("free but unreachable: {}", set.unreachable.join(", "));
    }
}

fn write_outputs(out: &Path, net: &Net, marking: &Marking, routes: &[LotRoute]) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let pnml = out.join("net.pnml");
    std::fs::write(&pnml, net.to_pnml()).with_context(|| format!("writing {}", pnml.display()))?;
    let dot = out.join("net.dot");
    std::fs::write(&dot, net.to_dot(marking))
        .with_context(|| format!("writing {}", dot.display()))?;
    let json = out.join("routes.json");
    let text = serde_json::to_string_pretty(routes).context("serialising routes")?;
    std::fs::write(&json, text + "\n").with_context(|| format!("writing {}", json.display()))?;
    println!(
        "wrote {}, {}, {}",
        pnml.display(),
        dot.display(),
        json.display()
    );
    let svg = out.join("net.svg");
    match Command::new("dot")
        .arg("-Tsvg")
        .arg(&dot)
        .arg("-o")
        .arg(&svg)
        .output()
    {
        Ok(o) if o.status.success() => println!("wrote {}", svg.display()),
        Ok(o) => println!(
            "net.svg skipped: dot failed: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(_) => println!("net.svg skipped: Graphviz `dot` is not on PATH"),
    }
    Ok(())
}
