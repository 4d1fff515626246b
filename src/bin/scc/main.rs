//! `scc`: the command line of libscc. One subcommand per capability; human-readable tables by
//! default, `--json` for scripts (a stable contract: field names are the Rust field names, SI units).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod fracture;
mod lbox;
mod mix;
mod output;
mod quantities;
mod slump;
mod sph;

#[derive(Parser)]
#[command(name = "scc", version, about = "Self-compacting concrete: mix design, fracture, L-box flow", long_about = None)]
struct Cli {
    /// Print machine-readable JSON instead of tables.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mix design to a target strength and plastic viscosity (thesis Ch. 4).
    #[command(subcommand)]
    Mix(mix::MixCommand),
    /// Fracture energy, hinge model and inverse analysis (thesis Ch. 6).
    #[command(subcommand)]
    Fracture(fracture::FractureCommand),
    /// L-box flow simulation, validation against the laboratory, aggregates (thesis Ch. 7).
    #[command(subcommand)]
    Lbox(lbox::LboxCommand),
    /// Slump-flow and J-ring tests simulated (EN 12350-8, -12; thesis §2.10).
    #[command(subcommand)]
    Slump(slump::SlumpCommand),
    /// Rheology identified from a test the user has (the slump flow).
    #[command(subcommand)]
    Rheology(slump::RheologyCommand),
    /// The SPH engine on its benchmark scenes (SPlisHSPlasH's dam break).
    #[command(subcommand)]
    Sph(sph::SphCommand),
    /// The test apparatus served, each with its settings (defaults) and outputs: the names
    /// the FMU, the CSV and JSON columns and the C structs use.
    Apparatus {
        /// Only this apparatus (e.g. lbox).
        name: Option<String>,
    },
}

fn apparatus(name: Option<String>, json: bool) -> output::CliResult {
    let chosen: Vec<_> = scc::apparatus::REGISTRY
        .iter()
        .filter(|a| name.as_deref().is_none_or(|n| n == a.name))
        .collect();
    if chosen.is_empty() {
        let known: Vec<&str> = scc::apparatus::REGISTRY.iter().map(|a| a.name).collect();
        return Err(format!(
            "no apparatus {:?}; served: {}",
            name.unwrap_or_default(),
            known.join(", ")
        )
        .into());
    }
    if json {
        let list: Vec<_> = chosen
            .iter()
            .map(|a| serde_json::json!({"name": a.name, "description": a.description, "table": (a.table)()}))
            .collect();
        return output::print_json(&list);
    }
    for a in chosen {
        println!("{}: {}", a.name, a.description);
        println!(
            "  {:<18} {:>4} {:<12} {:<8} {:<7} {:<8} description",
            "name", "id", "causality", "type", "unit", "default"
        );
        for r in (a.table)() {
            println!(
                "  {:<18} {:>4} {:<12} {:<8} {:<7} {:<8} {}",
                r.name,
                r.id,
                r.causality,
                r.kind,
                r.unit,
                r.default.as_deref().unwrap_or(""),
                r.description
            );
        }
    }
    Ok(())
}

/// Restores the default SIGPIPE action, so `scc ... | head` ends quietly like other Unix
/// tools instead of panicking on a closed pipe (Rust ignores SIGPIPE by default).
#[cfg(unix)]
fn default_sigpipe() {
    unsafe extern "C" {
        fn signal(signum: i32, handler: usize) -> usize;
    }
    const SIGPIPE: i32 = 13;
    const SIG_DFL: usize = 0;
    // SAFETY: installing the default disposition for SIGPIPE has no preconditions.
    unsafe { signal(SIGPIPE, SIG_DFL) };
}

#[cfg(not(unix))]
fn default_sigpipe() {}

fn main() -> ExitCode {
    default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Mix(cmd) => mix::run(cmd, cli.json),
        Command::Fracture(cmd) => fracture::run(cmd, cli.json),
        Command::Lbox(cmd) => lbox::run(cmd, cli.json),
        Command::Slump(cmd) => slump::run(cmd, cli.json),
        Command::Rheology(cmd) => slump::rheology(cmd, cli.json),
        Command::Sph(cmd) => sph::run(cmd, cli.json),
        Command::Apparatus { name } => apparatus(name, cli.json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
