//! `scc`: the command line of libscc. One subcommand per capability; human-readable tables by
//! default, `--json` for scripts (a stable contract: field names are the Rust field names, SI units).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod fracture;
mod lbox;
mod mix;
mod output;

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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
