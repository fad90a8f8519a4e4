//! The files' contents: the trajectory as CSV (the CLI's columns), the
//! scenario plus metrics as JSON (with the app version and every
//! parameter) and the window as PNG, and what a dropped `.json` scenario
//! (an export, a `dipc simulate --json` output or a bare scenario), `.csv`
//! trajectory or `.csv` rig log holds.

use eframe::egui;
use serde_json::{json, Value};

use crate::app::session::live::Live;
use crate::rig::{ColumnMap, RigLog};
use crate::sim::csv::{self, CsvWriter};
use crate::sim::{Outcome, Sample, Trace};

use crate::sim::share::{self, Shared};

/// The trajectory as CSV.
pub fn trajectory_csv(trace: &Trace) -> Vec<u8> {
    let mut w = CsvWriter::new(Vec::new()).expect("writing to memory");
    for s in trace.iter() {
        w.write(s).expect("writing to memory");
    }
    w.into_inner().expect("writing to memory")
}

/// The scenario and the run's metrics as JSON: `link` (the share fragment,
/// with the playback speed) and every scenario key of
/// [`crate::sim::json::scenario`], which import reads back exactly.
pub fn scenario_json(s: &Shared, live: &Live) -> String {
    let mut o = serde_json::Map::new();
    o.insert("app".into(), json!("dipc"));
    o.insert("version".into(), json!(crate::VERSION));
    o.insert("link".into(), json!(share::encode(s)));
    o.extend(crate::sim::json::scenario(&s.scenario));
    let run = Outcome::of(
        live.controller(),
        live.metrics().clone(),
        *live.state(),
        None,
    );
    let mut metrics = crate::sim::json::metrics(&run);
    metrics.insert("t".into(), crate::sim::json::num(live.t()));
    o.insert("metrics".into(), Value::Object(metrics));
    serde_json::to_string_pretty(&Value::Object(o)).expect("JSON of plain values")
}

/// What a dropped file holds.
#[derive(Debug)]
pub enum Import {
    Scenario(Box<Shared>, Vec<String>),
    Trajectory(Vec<Sample>),
    RigLog(RigLog),
}

/// Reads a `.json` scenario (as [`crate::sim::json::read_scenario`]: an
/// export, a `dipc simulate --json` output or a bare scenario; the speed
/// is the export's link's, else `defaults`'), a `.csv` trajectory or a
/// `.csv` rig log (told apart by the header, [`RigLog::is_rig_header`]);
/// errors name the key and line, or the row (line) and column, in a rig
/// log's case as `dipc identify` says it. A scenario that cannot run is
/// refused.
pub fn import(name: &str, bytes: &[u8], defaults: Shared) -> Result<Import, String> {
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".csv") {
        if RigLog::is_rig_header(header(bytes), &ColumnMap::default()) {
            return RigLog::read(bytes, &ColumnMap::default())
                .map(Import::RigLog)
                .map_err(|e| format!("{name}: {e}"));
        }
        return csv::read(bytes)
            .map(Import::Trajectory)
            .map_err(|e| format!("{name}: {e}"));
    }
    if !lower.ends_with(".json") {
        return Err(format!(
            "{name}: expected a .json scenario, a .csv trajectory or a .csv rig log"
        ));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| format!("{name}: not UTF-8 text: {e}"))?;
    let scenario = crate::sim::json::read_scenario(text).map_err(|e| format!("{name}: {e}"))?;
    // A costly method's plan is left to the pool (the session waits for it).
    scenario
        .check()
        .map_err(|e| format!("{name}: the scenario cannot run: {e}"))?;
    // read_scenario has checked that a `link` is a link.
    let speed = serde_json::from_str::<Value>(text)
        .ok()
        .and_then(|v| v.get("link")?.as_str().map(str::to_owned))
        .map_or(defaults.speed, |l| {
            share::decode(&l, defaults.clone()).0.speed
        });
    Ok(Import::Scenario(
        Box::new(Shared {
            scenario,
            speed,
            ..Shared::default()
        }),
        Vec::new(),
    ))
}

/// A CSV's header: its first line that is not a `#` comment (a rig
/// log's reader skips those).
fn header(bytes: &[u8]) -> &str {
    bytes
        .split(|b| *b == b'\n')
        .find(|l| !l.starts_with(b"#"))
        .and_then(|l| std::str::from_utf8(l).ok())
        .unwrap_or_default()
}

/// An RGBA screenshot as PNG.
pub fn png(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let [w, h] = image.size;
    let mut enc = png::Encoder::new(&mut out, w as u32, h as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer
        .write_image_data(image.as_raw())
        .map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::session::live::Live;

    #[test]
    fn a_rig_log_is_told_from_a_trajectory_by_its_header() {
        let log = b"# bench 3\nt,x,th1,th2,u1,u2\n0,0,-1.57,0,0,0\n0.001,0,-1.57,0,0.5,0\n";
        match import("bench.csv", log, Shared::default()).unwrap() {
            Import::RigLog(l) => assert_eq!(l, RigLog::read(log, &ColumnMap::default()).unwrap()),
            other => panic!("{other:?}"),
        }
        // Refused with `dipc identify`'s line.
        let bad = b"t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0,0,0,0,0,0\n";
        let e = import("bench.csv", bad, Shared::default()).unwrap_err();
        assert_eq!(
            e,
            "bench.csv: line 3, column `t`: time 0 does not come after 0 (the row before)"
        );
    }

    #[test]
    fn exports_import_back_exactly() {
        let mut s = Shared::default();
        s.scenario.gains.k1 = 1.7;
        s.scenario.realism.rail_half = Some(0.4);
        s.scenario.realism.u1_noise = Some(0.5);
        s.scenario.t_end = 9.0;
        s.scenario.perturbations =
            vec![crate::sim::Perturbation::parse("hold", "tip2:0.2:0.6").unwrap()];
        s.speed = 2.0;
        let mut live = Live::new(&s.scenario).unwrap();
        live.advance(0.8);
        let text = scenario_json(&s, &live);
        match import("run.json", text.as_bytes(), Shared::default()).unwrap() {
            Import::Scenario(back, messages) => {
                assert_eq!(*back, s);
                assert!(messages.is_empty());
            }
            other => panic!("{other:?}"),
        }
        let bytes = trajectory_csv(live.trace());
        match import("run.CSV", &bytes, Shared::default()).unwrap() {
            Import::Trajectory(rows) => {
                assert_eq!(rows.len(), live.trace().len());
                assert!(rows.iter().zip(live.trace().iter()).all(|(a, b)| a == b));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn an_export_made_mid_run_replays_to_the_same_metrics() {
        // A 7 s run with a push, exported while it plays: its horizon is the
        // time reached, and `dipc simulate --scenario` of the file (read as
        // the CLI reads it, run to its horizon) ends on the app's metrics.
        let mut s = crate::app::session::Session::new(None, 1.0).unwrap();
        while s.live().t() < 3.0 {
            s.advance_frame(1.0 / 30.0, 0.0);
        }
        s.push();
        while s.live().t() < 7.0 {
            s.advance_frame(1.0 / 30.0, 0.0);
        }
        let text = scenario_json(&s.shared(), s.live());
        let scn = crate::sim::json::read_scenario(&text).unwrap();
        assert_eq!(scn.t_end, s.live().sim_t());
        let mut sim = scn.build().unwrap();
        let mut metrics = crate::sim::Metrics::new(scn.peak_dt);
        crate::sim::run::run(
            &mut sim,
            scn.t_end,
            &mut metrics,
            crate::sim::run::Rows::Steps,
            |_| {},
        )
        .unwrap();
        assert_eq!(&metrics, s.live().metrics());
        assert_eq!(Some(&sim.sample()), s.live().trace().last());
    }

    #[test]
    fn the_csv_of_a_20_s_run_at_5_khz_is_the_clis_every_row() {
        let mut scn = crate::sim::Scenario::default();
        scn.realism.control_rate = Some(5000.0);
        let mut live = Live::new(&scn).unwrap();
        while live.t() < 20.0 {
            live.advance(0.5);
            assert!(live.failure.is_none(), "{:?}", live.failure);
        }
        let app = trajectory_csv(live.trace());
        // The core's run loop and CSV writer, as `dipc simulate --csv`,
        // to where the app's last step ended.
        let mut sim = scn.build().unwrap();
        let mut metrics = crate::sim::Metrics::new(scn.peak_dt);
        let mut w = CsvWriter::new(Vec::new()).unwrap();
        let rows = crate::sim::run::Rows::Steps;
        crate::sim::run::run(&mut sim, live.sim_t(), &mut metrics, rows, |s| {
            w.write(s).unwrap()
        })
        .unwrap();
        let cli = w.into_inner().unwrap();
        let lines = app.iter().filter(|&&b| b == b'\n').count();
        // Two rows a control step (both sides of each sample) and t = 0.
        assert!(lines > 2 * 100_000, "{lines} lines");
        assert_eq!(live.trace().iter().next().unwrap().t, 0.0);
        assert!(app == cli, "{lines} lines against the core's {}", {
            cli.iter().filter(|&&b| b == b'\n').count()
        });
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        let d = Shared::default();
        let e = import("a.json", b"{\"version\": 1}", d.clone()).unwrap_err();
        assert!(e.contains("not a scenario"), "{e}");
        let e = import("a.json", b"{\"t_end\": 1,\n \"speed\": 1}", d.clone()).unwrap_err();
        assert!(e.contains("line 2: `speed`: unknown field"), "{e}");
        let e = import("a.json", b"{\"t_end\": -1}", d.clone()).unwrap_err();
        assert!(e.contains("cannot run: t_end must be positive"), "{e}");
        let e = import("a.json", b"{nope", d.clone()).unwrap_err();
        assert!(e.starts_with("a.json:"), "{e}");
        let e = import("a.txt", b"", d.clone()).unwrap_err();
        assert!(e.contains(".csv"), "{e}");
        let e = import("a.csv", b"t,x\n0,0\n", d.clone()).unwrap_err();
        assert!(e.contains("row 1, column xdot"), "{e}");
    }
}
