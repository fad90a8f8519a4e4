//! `dipc bench`: wall time of a scenario built as `dipc simulate` builds
//! it (preset, controller, tolerances, solver), no I/O.

use std::time::Instant;

use super::args::BenchArgs;

pub fn run(args: &BenchArgs) -> Result<(), String> {
    if args.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let scn = args.base.scenario(Some(args.t_end))?;
    let once = || -> Result<(u64, f64), String> {
        let t0 = Instant::now();
        let mut sim = scn.build().map_err(|e| e.to_string())?;
        sim.run_until(scn.t_end, |_, _| {})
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
        "preset={} controller={} solver={} rtol={:e} atol={:e} t_end={} runs={} (building the controller, with its LQR design, is inside each run)",
        args.base.preset.name(),
        scn.controller.as_str(),
        scn.solver.scheme.name(),
        scn.solver.rtol,
        scn.solver.atol,
        args.t_end,
        args.runs
    );
    println!("median_ms={median:.4} min_ms={:.4} steps={steps}", times[0]);
    Ok(())
}
