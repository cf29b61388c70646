//! `autopark fuzzy eval` and `autopark fuzzy export`: the fuzzy engine of a
//! controller file on its own, so that a user can probe it or hand it to another
//! tool (fuzzylite reads FLL, IEC 61131-7 tools read FCL).

use anyhow::{bail, Context, Result};
use fuzzy::Engine;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `autopark fuzzy`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: FuzzyCommand,
}

#[derive(clap::Subcommand)]
enum FuzzyCommand {
    /// Evaluate an engine once and print each output as NAME=VALUE.
    Eval(EvalArgs),
    /// Write an engine in FLL or FCL.
    Export(ExportArgs),
}

/// Arguments of `autopark fuzzy eval`.
#[derive(clap::Args)]
struct EvalArgs {
    /// Engine file: FLL (fuzzylite), or FCL if the name ends in `.fcl`.
    file: PathBuf,
    /// An input value as NAME=VALUE; give one for every input of the engine.
    /// For the two-stage controller: u1, u2 and theta_e_in in degrees, d_e in metres.
    #[arg(long = "input", value_name = "NAME=VALUE")]
    inputs: Vec<String>,
}

/// File formats of `export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// fuzzylite's FLL.
    Fll,
    /// IEC 61131-7 FCL.
    Fcl,
}

/// Arguments of `autopark fuzzy export`.
#[derive(clap::Args)]
struct ExportArgs {
    /// Engine file: FLL, or FCL if the name ends in `.fcl`.
    file: PathBuf,
    /// Output format.
    #[arg(long, value_enum)]
    format: Format,
    /// Write here instead of standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Reads an engine; errors name the file and (from the parser) the line.
pub fn load_engine(path: &Path) -> Result<Engine> {
    let text = crate::files::read_text(path, "reading")?;
    let is_fcl = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("fcl"));
    let parsed = if is_fcl {
        fuzzy::fcl::from_fcl(&text)
    } else {
        fuzzy::fll::from_fll(&text)
    };
    parsed.with_context(|| {
        format!(
            "{}: not a valid {} engine",
            path.display(),
            if is_fcl { "FCL" } else { "FLL" }
        )
    })
}

/// Parses the `--input NAME=VALUE` arguments against the engine's inputs, in
/// the engine's input order.
fn input_values(engine: &Engine, args: &[String]) -> Result<Vec<f64>> {
    let names: Vec<&str> = engine.inputs().iter().map(|v| v.name.as_str()).collect();
    let mut given: BTreeMap<&str, f64> = BTreeMap::new();
    for a in args {
        let Some((name, value)) = a.split_once('=') else {
            bail!("--input {a}: expected NAME=VALUE");
        };
        let name = name.trim();
        let Some(&known) = names.iter().find(|n| **n == name) else {
            bail!(
                "--input {a}: the engine has no input `{name}` (its inputs: {})",
                names.join(", ")
            );
        };
        let v: f64 = value
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .with_context(|| format!("--input {a}: `{}` is not a finite number", value.trim()))?;
        if given.insert(known, v).is_some() {
            bail!("--input {a}: `{name}` given twice");
        }
    }
    let missing: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !given.contains_key(n))
        .collect();
    if !missing.is_empty() {
        bail!(
            "--input: no value for {} (give every input of the engine: {})",
            missing.join(", "),
            names.join(", ")
        );
    }
    Ok(names
        .iter()
        .map(|n| given.get(n).copied().unwrap_or(0.0))
        .collect())
}

fn eval(args: EvalArgs) -> Result<()> {
    let mut engine = load_engine(&args.file)?;
    let values = input_values(&engine, &args.inputs)?;
    let names: Vec<String> = engine.outputs().iter().map(|v| v.name.clone()).collect();
    let outcomes = engine
        .evaluate(&values)
        .with_context(|| format!("evaluating {}", args.file.display()))?;
    for (name, o) in names.iter().zip(outcomes) {
        println!("{name}={}", o.value);
        if !o.fired {
            eprintln!(
                "note: no rule concluded on `{name}`; {} is its default",
                o.value
            );
        }
    }
    Ok(())
}

fn export(args: ExportArgs) -> Result<()> {
    let engine = load_engine(&args.file)?;
    let text = match args.format {
        Format::Fll => fuzzy::fll::to_fll(&engine),
        Format::Fcl => fuzzy::fcl::to_fcl(&engine),
    };
    match &args.out {
        Some(p) => {
            if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
            }
            std::fs::write(p, text).with_context(|| format!("writing {}", p.display()))?;
            eprintln!("wrote {}", p.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}

/// `autopark fuzzy`.
pub fn run(args: Args) -> Result<()> {
    match args.command {
        FuzzyCommand::Eval(a) => eval(a),
        FuzzyCommand::Export(a) => export(a),
    }
}
