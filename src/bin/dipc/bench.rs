//! `dipc bench`: wall time of the preset's scenario, no I/O.

use std::time::Instant;

use dipc::control::SwingUp;
use dipc::sim::{Options, Simulation};

use super::args::BenchArgs;

pub fn run(args: &BenchArgs) -> Result<(), String> {
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let scn = args.preset.scenario();
    let (params, gains, init) = (scn.params, scn.gains, scn.initial);
    let once = || -> Result<(u64, f64), String> {
        let t0 = Instant::now();
        let c = SwingUp::new(params, gains, &init).map_err(|e| e.to_string())?;
        let mut sim =
            Simulation::new(params, c, init, Options::default()).map_err(|e| e.to_string())?;
        sim.run_until(args.t_end, |_, _| {})
            .map_err(|e| e.to_string())?;
        Ok((sim.stats().accepted, t0.elapsed().as_secs_f64() * 1e3))
    };
    let (steps, _) = once()?;
    let mut times = Vec::with_capacity(args.runs);
    for _ in 0..args.runs {
        times.push(once()?.1);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "preset={} t_end={} runs={} (SwingUp::new, with its LQR design, is inside each run)",
        args.preset.name(),
        args.t_end,
        args.runs
    );
    println!("median_ms={median:.4} min_ms={:.4} steps={steps}", times[0]);
    Ok(())
}
