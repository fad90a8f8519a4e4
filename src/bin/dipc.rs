//! The headless CLI. `dipc simulate` runs one scenario and writes CSV, JSON
//! and a metrics table; `dipc bench` times the paper's scenario. Errors
//! print one line and exit with status 2.

// The crate root sits in src/bin/, so its modules are named by path.
#[path = "dipc/args.rs"]
mod args;
#[path = "dipc/bench.rs"]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
#[path = "dipc/plot.rs"]
mod plot;
#[path = "dipc/report.rs"]
mod report;
#[path = "dipc/simulate.rs"]
mod simulate;

use std::process::ExitCode;

use args::{Cli, Command};
use clap::Parser;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let rendered = e.render().to_string();
            let line = rendered
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("error");
            eprintln!("{line} (see `dipc --help`)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::Bench(args) => bench::run(&args),
        #[cfg(not(target_arch = "wasm32"))]
        Command::Plot(args) => plot::run(&args),
        #[cfg(target_arch = "wasm32")]
        Command::Plot(_) => Err("plot is not available in a wasm build".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
