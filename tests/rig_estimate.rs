//! The rig-ready observer (docs/rig.md §4): on the model, fed with encoder
//! counts and the inputs sent, its estimate converges to the true state
//! and an LQR balancing on it keeps the pendulum up where one on
//! differenced counts does not.

use dipc::control::{Controller, Law, Lqr, LqrWeights, ModeId, Output, Realism, Realistic};
use dipc::model::{Params, State};
use dipc::sim::csv::{self, CsvWriter};
use dipc::sim::{Preset, Sample, Scenario, Simulation};
use dipc::solver::Options;

#[derive(Clone, Debug)]
struct Balance(Lqr);

impl Controller for Balance {
    fn output(&self, _t: f64, s: &State) -> Output {
        Output {
            law: Law::LQR,
            ..self.0.output(s)
        }
    }
    fn mode(&self) -> ModeId {
        ModeId::CONSTANT
    }
    fn model(&self) -> Option<Params> {
        Some(Params::paper())
    }
}

/// 4096 counts, 2.3e-5 m, at 1 kHz, from 0.05 rad off the top.
fn encoders(sigma: Option<f64>) -> Realism {
    Realism {
        control_rate: Some(1000.0),
        enc_counts: Some(4096.0),
        enc_cart: Some(2.3e-5),
        estimator: sigma,
        ..Realism::default()
    }
}

/// Runs 5 s; the largest estimate error over the last 4 s per component
/// (if an estimator runs), and the largest |angle from the top| then.
fn run(realism: Realism) -> (Option<[f64; 6]>, f64) {
    let p = Params::paper();
    let lqr = Lqr::design_sampled(&p, &LqrWeights::default(), 1e-3, None).unwrap();
    let c = Realistic::new(Balance(lqr), realism).unwrap();
    let s0 = State::from_array([
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2 + 0.05,
        0.0,
        -0.05,
        0.0,
    ]);
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut err: Option<[f64; 6]> = None;
    let mut worst: f64 = 0.0;
    for k in 1..=5000 {
        let t = k as f64 * 1e-3;
        while sim.t() < t - 1e-12 {
            if sim.step(t).is_err() {
                return (err, f64::INFINITY);
            }
        }
        let s = *sim.state();
        if t > 1.0 {
            let e = s.upright_error();
            worst = worst.max(e[2].abs()).max(e[4].abs());
            if let Some((at, est)) = sim.controller().estimate() {
                // The estimate of this instant's sample, against the truth.
                if (at - t).abs() < 1e-9 {
                    let d: [f64; 6] =
                        std::array::from_fn(|i| (est.to_array()[i] - s.to_array()[i]).abs());
                    let e = err.get_or_insert([0.0; 6]);
                    for i in 0..6 {
                        e[i] = e[i].max(d[i]);
                    }
                }
            }
        }
        if worst > 1.0 {
            return (err, worst);
        }
    }
    (err, worst)
}

#[test]
fn the_observer_converges_and_balances_on_counts() {
    // Differenced counts: the encoders' own velocity estimate, no observer.
    let (none, plain) = run(encoders(None));
    assert!(
        none.is_none() && plain < 0.01,
        "the LQR balances on counts too: {plain}"
    );
    let (err, with) = run(encoders(Some(0.1)));
    let err = err.expect("an estimate");
    eprintln!("σ 0.1: worst angle {with}, estimate error {err:?}");
    // Positions within a count (2.3e-5 m, 2π/4096 = 1.53e-3 rad); angular
    // velocities within a tenth of what one count per sample reads (1.53
    // rad/s, a differenced count's step), the cart's within 0.45 of its
    // (2.3e-2 m/s): measured 7.4e-3 m/s, 0.050 and 0.039 rad/s.
    let bound = [2.3e-5, 1.0e-2, 1.53e-3, 0.153, 1.53e-3, 0.153];
    for i in 0..6 {
        assert!(
            err[i] < bound[i],
            "component {i}: {} ≥ {}",
            err[i],
            bound[i]
        );
    }
    assert!(with < 0.01, "balanced on the estimate: {with}");
    // A gain for much more process noise trusts the counts: its velocities
    // are as rough as differenced counts (so the gain is what filters).
    let (rough, _) = run(encoders(Some(30.0)));
    let rough = rough.expect("an estimate");
    eprintln!("σ 30: estimate error {rough:?}");
    assert!(
        rough[3] > 5.0 * err[3] && rough[5] > 5.0 * err[5],
        "{rough:?}"
    );
}

/// Every row of a run as the CSV writer is given them (each sample with
/// its estimate error, if the controller has an observer); the CSV's bytes.
fn rows_and_csv(scn: &Scenario) -> (Vec<Sample>, Vec<u8>) {
    let mut sim = scn.build().unwrap();
    let mut rows = Vec::new();
    let mut row = |sim: &dipc::sim::Run| {
        let s = sim.sample();
        assert_eq!(
            s.estimate_error,
            sim.controller().estimate_error(s.t, &s.state),
            "the sample carries the observer's error at its instant"
        );
        // At a sample's instant: the observer's estimate minus the truth.
        if let (Some((at, est)), Some(e)) = (sim.controller().estimate(), s.estimate_error) {
            if at == s.t {
                let (est, x) = (est.to_array(), s.state.to_array());
                assert_eq!(e, std::array::from_fn(|i| est[i] - x[i]));
            }
        }
        rows.push(s);
    };
    row(&sim);
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).unwrap();
        row(&sim);
    }
    let mut w = CsvWriter::new(Vec::new()).unwrap();
    for s in &rows {
        w.write(s).unwrap();
    }
    (rows, w.into_inner().unwrap())
}

/// The estimate's error is recorded with the run: six CSV columns when the
/// observer is on (estimate − true at each row, read back exactly), none
/// and the same bytes as ever when it is off.
#[test]
fn the_estimate_error_is_recorded_only_with_an_observer() {
    let mut rig = Preset::Rig.scenario();
    rig.t_end = 2.0;
    let (rows, bytes) = rows_and_csv(&rig);
    let text = std::str::from_utf8(&bytes).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let want: Vec<&str> = csv::COLUMNS
        .iter()
        .chain(&csv::ERROR_COLUMNS)
        .copied()
        .collect();
    assert_eq!(header, want);
    assert!(
        rows.iter().all(|s| s.estimate_error.is_some()),
        "every row has an error"
    );
    assert_eq!(csv::read(&bytes).unwrap(), rows);
    // At the samples' instants the error is the observer's estimate there
    // minus the truth; over the catch's balance (after 1.8 s) it is within
    // a count on the angles and the cart.
    let mut at_samples = 0;
    for s in &rows {
        let e = s.estimate_error.unwrap();
        let k = (s.t * 1e3).round();
        if (s.t - k * 1e-3).abs() < 1e-12 && s.t > 1.8 {
            at_samples += 1;
            assert!(
                e[0].abs() < 2.3e-5 && e[2].abs() < 1.53e-3 && e[4].abs() < 1.53e-3,
                "{e:?}"
            );
        }
        assert!(e.iter().all(|v| v.is_finite()));
    }
    assert!(at_samples > 100, "{at_samples}");

    // The same bench without the observer: no error, the plain header, and
    // the writer's bytes are those of the twelve-column rows.
    let mut plain = rig.clone();
    plain.realism.estimator = None;
    plain.realism.ekf = None;
    let (rows, bytes) = rows_and_csv(&plain);
    assert!(rows.iter().all(|s| s.estimate_error.is_none()));
    let text = std::str::from_utf8(&bytes).unwrap();
    assert_eq!(text.lines().next().unwrap(), csv::COLUMNS.join(","));
    assert!(text.lines().all(|l| l.split(',').count() == 12));
    assert_eq!(csv::read(&bytes).unwrap(), rows);
}
