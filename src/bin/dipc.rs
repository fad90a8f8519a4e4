//! The headless CLI. `dipc simulate` runs one scenario and writes CSV, JSON
//! and a metrics table; `dipc bench` times the paper's scenario; `dipc
//! sweep` runs a grid and `dipc basin` seeded random starts. Errors
//! print one line and exit with status 2; a run that stops early (the
//! rail's end, a divergence, the step budget) writes what it has and exits
//! with status 3.

// The CLI is native: on wasm32 (where the library runs in the browser) the
// binary is an empty shell, so `cargo clippy --target wasm32` still builds.
// Its modules live in src/bin/dipc/.
#[cfg(not(target_arch = "wasm32"))]
#[path = "dipc"]
mod cli {
    mod args;
    mod basin;
    mod bench;
    mod excite;
    mod identify;
    mod plot;
    mod push_margin;
    mod report;
    mod robustness;
    mod simulate;
    mod sweep;
    mod tune;

    use std::process::ExitCode;

    use args::Command;

    pub fn main() -> ExitCode {
        let cli = match args::parse() {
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
            Command::Simulate(args) => match report::run(&args) {
                Ok(Some(why)) => {
                    eprintln!("run stopped: {why}");
                    return ExitCode::from(3);
                }
                other => other.map(|_| ()),
            },
            Command::Bench(args) => bench::run(&args),
            Command::Plot(args) => plot::run(&args),
            Command::Sweep(args) => sweep::run(&args),
            Command::Basin(args) => basin::run(&args),
            Command::Robustness(args) => robustness::run(&args),
            Command::Tune(args) => tune::run(&args),
            Command::PushMargin(args) => push_margin::run(&args),
            Command::Identify(args) => identify::run(&args),
            Command::Excite(args) => excite::run(&args),
        };
        match result {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
