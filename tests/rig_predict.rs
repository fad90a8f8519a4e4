//! Delay prediction of the rig-ready controller (docs/rig.md §3): on the
//! controller's own model with a pure delay, predicting the state to the
//! instant the command acts recovers the undelayed closed loop.

use dipc::control::{Controller, Law, Lqr, LqrWeights, ModeId, Output, Realism, Realistic};
use dipc::model::{Params, State};
use dipc::sim::Simulation;
use dipc::solver::Options;

/// LQR about the upright plus a known excitation from 0.1 s on: a law that
/// depends on the time as well as on the state.
#[derive(Clone, Debug)]
struct Excited(Lqr);

impl Controller for Excited {
    fn output(&self, t: f64, s: &State) -> Output {
        let mut out = self.0.output(s);
        if t >= 0.1 {
            out.u[0] += 2.0 * libm::sin(std::f64::consts::TAU * 1.3 * (t - 0.1));
            out.u[1] += 0.2 * libm::sin(std::f64::consts::TAU * 0.7 * (t - 0.1));
        }
        out.law = Law::LQR;
        out
    }
    fn mode(&self) -> ModeId {
        ModeId::CONSTANT
    }
    fn model(&self) -> Option<Params> {
        Some(Params::paper())
    }
}

fn upright() -> State {
    State::from_array([0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0])
}

/// The state every 10 ms over 3 s of the loop seen through `realism`
/// (`None` once it leaves 1 rad of the top).
fn trajectory(realism: Realism) -> Vec<[f64; 6]> {
    let p = Params::paper();
    let c = Excited(Lqr::design(&p, &LqrWeights::default()).unwrap());
    let mut sim = Simulation::new(
        p,
        Realistic::new(c, realism).unwrap(),
        upright(),
        Options::default(),
    )
    .unwrap();
    let mut out = Vec::new();
    for k in 1..=300 {
        let t = k as f64 * 0.01;
        while sim.t() < t - 1e-12 {
            if sim.step(t).is_err() {
                return out;
            }
        }
        let s = sim.state().to_array();
        if (s[2] - std::f64::consts::FRAC_PI_2).abs() > 1.0 {
            return out;
        }
        out.push(s);
    }
    out
}

/// How far `run` strays from `reference`: infinite if it left the top.
fn distance(reference: &[[f64; 6]], run: &[[f64; 6]]) -> f64 {
    if run.len() < reference.len() {
        f64::INFINITY
    } else {
        largest_difference(reference, run)
    }
}

fn largest_difference(a: &[[f64; 6]], b: &[[f64; 6]]) -> f64 {
    assert_eq!(a.len(), b.len(), "one run left the top");
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(u, v)| (u - v).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn the_predictor_removes_a_pure_delay_on_the_model() {
    let rate = 1000.0;
    let undelayed = Realism {
        control_rate: Some(rate),
        ..Realism::default()
    };
    let reference = trajectory(undelayed);
    assert_eq!(reference.len(), 300);
    let swing = reference.iter().map(|s| s[0].abs()).fold(0.0, f64::max);
    assert!(swing > 1e-2, "the excitation moves the cart: {swing}");
    // Whole numbers of samples: the delayed commands then act on the
    // undelayed run's sample grid (at 12.5 ms the holds are shifted by half
    // a sample, and the runs differ by 1.7e-5).
    for delay in [0.003, 0.012] {
        let delayed = Realism {
            delay: Some(delay),
            ..undelayed
        };
        let predicted = trajectory(Realism {
            predict_delay: Some(delay),
            ..delayed
        });
        let err = largest_difference(&reference, &predicted);
        eprintln!("delay {delay} s: predicted run within {err:e} of the undelayed one");
        assert!(err < 1e-6, "delay {delay}: {err}");
        // Without the prediction the delayed loop is another loop (or lost).
        let off = distance(&reference, &trajectory(delayed));
        eprintln!("delay {delay} s: unpredicted run {off:e} away");
        assert!(off > 1e-3, "delay {delay}: {off}");
    }
}

#[test]
fn a_wrongly_believed_delay_is_not_removed() {
    let undelayed = Realism {
        control_rate: Some(1000.0),
        ..Realism::default()
    };
    let reference = trajectory(undelayed);
    let predicted = trajectory(Realism {
        delay: Some(0.004),
        predict_delay: Some(0.002),
        ..undelayed
    });
    let err = if predicted.len() < reference.len() {
        f64::INFINITY
    } else {
        largest_difference(&reference, &predicted)
    };
    assert!(err > 1e-5, "{err}");
}

#[test]
fn inverting_a_believed_lag_makes_the_loop_the_short_lags_one() {
    let rate = 1000.0;
    let short = Realism {
        control_rate: Some(rate),
        actuator_lag: Some(1e-3),
        ..Realism::default()
    };
    let reference = trajectory(short);
    assert_eq!(reference.len(), 300);
    let slow = Realism {
        actuator_lag: Some(0.03),
        ..short
    };
    let inverted = trajectory(Realism {
        predict_lag: Some(0.03),
        invert_lag: Some(1e-3),
        ..slow
    });
    // At the samples the believed actuators reach what the short lag
    // would; between them the long lag's curve differs from the short
    // one's, so the runs are close, not equal.
    let err = largest_difference(&reference, &inverted);
    let off = distance(&reference, &trajectory(slow));
    eprintln!("30 ms lag inverted to 1 ms: {err:e} from the 1 ms loop; not inverted: {off:e}");
    assert!(err * 20.0 < off, "inverted {err}, plain {off}");
}
