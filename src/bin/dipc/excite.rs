//! `dipc excite`: an excitation for the bench (`dipc::rig::excite`),
//! written as t,u1,u2 at the control rate.

use std::fs::File;
use std::io::{BufWriter, Write};

use dipc::rig::excite::{excite, ExciteOptions};
use dipc::sim::csv::shortest;

use super::args::ExciteArgs;

/// `A:B` as two numbers.
fn pair(flag: &str, text: &str) -> Result<(f64, f64), String> {
    let (a, b) = text
        .split_once(':')
        .ok_or_else(|| format!("--{flag} `{text}`: expected A:B"))?;
    let num = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| format!("--{flag} `{text}`: `{v}` is not a number ≥ 0"))
    };
    Ok((num(a)?, num(b)?))
}

pub fn run(args: &ExciteArgs) -> Result<(), String> {
    let scn = args.base.scenario(None)?;
    let opts = ExciteOptions {
        duration: args.duration,
        band: pair("band", &args.band)?,
        peak: [args.peak_u1, args.peak_u2],
        pd: pair("pd", &args.pd)?,
        rail: scn
            .realism
            .rail_half
            .unwrap_or(ExciteOptions::default().rail),
        ..ExciteOptions::default()
    };
    let ex = excite(&scn, &opts)?;
    let file =
        File::create(&args.out).map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    let mut w = BufWriter::new(file);
    let mut buf = String::new();
    let io = |e: std::io::Error| format!("writing {}: {e}", args.out.display());
    writeln!(w, "t,u1,u2,kp,kd").map_err(io)?;
    let [kp, kd] = ex.commands.pd().expect("an excitation states its PD");
    for r in ex.commands.rows() {
        buf.clear();
        for (i, v) in [r[0], r[1], r[2], kp, kd].into_iter().enumerate() {
            if i > 0 {
                buf.push(',');
            }
            shortest(&mut buf, v);
        }
        writeln!(w, "{buf}").map_err(io)?;
    }
    w.flush().map_err(io)?;
    if let Some(path) = &args.rig_log {
        let file =
            File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        ex.log
            .write(BufWriter::new(file))
            .map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    println!(
        "wrote {}: {} rows over {} s; multisines {}–{} Hz without the links' modes at {:.3} and {:.3} Hz (±50 %), peaks {:.4} N and {:.4} N·m; the bench adds the stated cart-centring PD u1 += −kp·x − kd·ẋ on the measured x, kp = {} N/m, kd = {} N·s/m (columns kp, kd; dipc simulate --inputs runs it); on the scenario's model |x| ≤ {:.4} m (rail ±{} m), the links within {:.3} and {:.3} rad of hanging. Play it from hanging at rest (simulated: --init=0,0,-1.5707963267948966,0,0,0)",
        args.out.display(),
        ex.commands.rows().len(),
        args.duration,
        opts.band.0,
        opts.band.1,
        ex.modes[0],
        ex.modes[1],
        ex.peak[0],
        ex.peak[1],
        ex.pd.0,
        ex.pd.1,
        ex.extremes[0],
        opts.rail,
        ex.extremes[1],
        ex.extremes[2]
    );
    Ok(())
}
