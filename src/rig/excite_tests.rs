//! Pins the excitation: the modes it leaves out, its multisines, envelope
//! and controller, its refusals, its run and its lowering of the peaks.

use super::*;
use crate::control::ControllerKind;
use crate::model::{dynamics, energy, Params};
use crate::sim::Preset;
use nalgebra::Matrix2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A sampled rig with nothing else: no encoders, delay, noise or limits.
fn bare(rate: f64) -> Scenario {
    let mut s = Preset::Hanging.scenario();
    s.realism.control_rate = Some(rate);
    s
}

/// Options with `band`, PD (20, 5), a wide rail and large swings allowed.
fn loose(duration: f64, band: (f64, f64), peak: [Option<f64>; 2]) -> ExciteOptions {
    ExciteOptions {
        duration,
        band,
        peak,
        pd: (20.0, 5.0),
        rail: 50.0,
        swing: (1.5, 1.55),
    }
}

/// The modes from nalgebra: M⁻¹K's eigenvalues, K the Hessian of the
/// potential energy at hanging (central differences), M the links' block
/// of the mass matrix.
fn modes_by_eigen(p: &Params) -> [f64; 2] {
    let a = dynamics::mass_matrix(p, &crate::model::Trig::new(-FRAC_PI_2, 0.0));
    let m = Matrix2::new(a[1][1], a[1][2], a[2][1], a[2][2]);
    let v = |d1: f64, d2: f64| {
        let s = State::from_array([0.0, 0.0, -FRAC_PI_2 + d1, 0.0, d2, 0.0]);
        energy::potential(p, &s)
    };
    let h = 1e-4;
    let k11 = (v(h, 0.0) - 2.0 * v(0.0, 0.0) + v(-h, 0.0)) / (h * h);
    let k22 = (v(0.0, h) - 2.0 * v(0.0, 0.0) + v(0.0, -h)) / (h * h);
    let k12 = (v(h, h) - v(h, -h) - v(-h, h) + v(-h, -h)) / (4.0 * h * h);
    let k = Matrix2::new(k11, k12, k12, k22);
    let l = (m.try_inverse().unwrap() * k).eigenvalues().unwrap();
    let mut hz = [l[0].sqrt() / TAU, l[1].sqrt() / TAU];
    hz.sort_by(f64::total_cmp);
    hz
}

/// The swinging modes are det(K − ω²M) = 0's roots, lower first, for the
/// paper's links and for links of other masses, lengths and inertias.
#[test]
fn hanging_modes_are_the_links_generalized_eigenvalues() {
    let mut other = Params::paper();
    (other.m1, other.m2, other.l1, other.d1) = (0.31, 0.07, 0.45, 0.2);
    (other.d2, other.i1, other.i2, other.g) = (0.3, 0.006, 0.0009, 9.7);
    for p in [Params::paper(), other] {
        let want = modes_by_eigen(&p);
        let got = hanging_modes(&p);
        for i in 0..2 {
            assert!(
                (got[i] - want[i]).abs() < 1e-6 * want[i],
                "{got:?} vs {want:?}"
            );
        }
        assert!(got[1] > 1.5 * got[0], "{got:?}");
    }
}

/// The bins of each input's tones: multiples of 1/20 s (the period).
fn bins(e: &Exciter) -> [Vec<usize>; 2] {
    e.tones.each_ref().map(|t| {
        t.iter()
            .map(|(w, _, _)| {
                let b = w / TAU * 20.0;
                assert!((b - b.round()).abs() < 1e-9, "{b} not on a bin");
                b.round() as usize
            })
            .collect()
    })
}

/// Far from every band used here: nothing notched.
const FAR: [f64; 2] = [1e3, 2e3];

/// Bins from ceil(low × PERIOD) to floor(high × PERIOD), both kept when on
/// a bin; odd ones on the cart force, even ones on the torque; never bin 0.
#[test]
fn the_tones_sit_on_the_bands_bins_odd_on_the_force_even_on_the_torque() {
    let odd = |a: usize, b: usize| (a..=b).filter(|b| b % 2 == 1).collect::<Vec<_>>();
    let even = |a: usize, b: usize| (a..=b).filter(|b| b % 2 == 0).collect::<Vec<_>>();
    // 2.4 and 20.6 bins: ceil 3, floor 20.
    let e = Exciter::new(&loose(10.0, (0.12, 1.03), [None; 2]), [1.0; 2], FAR);
    assert_eq!(bins(&e), [odd(3, 20), even(3, 20)]);
    // Edges on bins 2 and 10: both in.
    let e = Exciter::new(&loose(10.0, (0.1, 0.5), [None; 2]), [1.0; 2], FAR);
    assert_eq!(bins(&e), [odd(2, 10), even(2, 10)]);
    // A band from 0: no constant (bin 0) on the torque.
    let e = Exciter::new(&loose(10.0, (0.0, 0.3), [None; 2]), [1.0; 2], FAR);
    assert_eq!(bins(&e), [vec![1, 3, 5], vec![2, 4, 6]]);
}

/// No bin in [m / NOTCH, m · NOTCH] of either mode (the edges out, the bins
/// just beyond in): modes 0.375 Hz (bins 5 to 11.25) and 3 Hz (40 to 90).
#[test]
fn no_tone_lies_within_the_notch_of_either_mode() {
    let e = Exciter::new(&loose(10.0, (0.05, 5.0), [None; 2]), [1.0; 2], [0.375, 3.0]);
    let kept: Vec<usize> = (1..=4).chain(12..=39).chain(91..=100).collect();
    let [u1, u2] = bins(&e);
    let mut all = [u1.clone(), u2.clone()].concat();
    all.sort_unstable();
    assert_eq!(all, kept);
    assert!(u1.iter().all(|b| b % 2 == 1) && u2.iter().all(|b| b % 2 == 0));
}

/// Schroeder's phases −π k(k − 1)/n (k from 1, n the input's tones) and
/// equal amplitudes.
#[test]
fn the_phases_are_schroeders_and_the_amplitudes_equal() {
    let e = Exciter::new(&loose(10.0, (0.1, 2.0), [None; 2]), [3.0, 0.5], FAR);
    for tones in &e.tones {
        let n = tones.len() as f64;
        assert!(n >= 19.0);
        for (i, &(_, a, p)) in tones.iter().enumerate() {
            let k = (i + 1) as f64;
            assert!((p + PI * k * (k - 1.0) / n).abs() < 1e-12, "tone {k}: {p}");
            assert_eq!(a, tones[0].1);
        }
    }
}

/// The sum's largest magnitude over a period, sampled far finer than the
/// design samples it, is the asked peak (the envelope at 1).
#[test]
fn the_multisines_peak_is_the_asked_peak() {
    let peak = [7.0, 0.3];
    let e = Exciter::new(&loose(30.0, (0.1, 5.0), [None; 2]), peak, [0.7, 1.3]);
    let mut top = [0.0f64; 2];
    // Every point of the design's grid, and three more between each two.
    let n = 80_000;
    for i in 0..=n {
        let t = FADE + PERIOD * i as f64 / n as f64;
        let u = e.feed_forward(t);
        for c in 0..2 {
            top[c] = top[c].max(u[c].abs());
        }
    }
    for c in 0..2 {
        assert!(
            top[c] >= peak[c] * (1.0 - 1e-9) && top[c] < peak[c] * 1.002,
            "{top:?}"
        );
    }
}

/// A hand-made exciter: one tone per input.
fn one_tone(duration: f64) -> Exciter {
    Exciter {
        tones: [vec![(3.0, 2.0, 0.5)], vec![(5.0, 0.25, -1.0)]],
        pd: (30.0, 7.0),
        duration,
    }
}

/// The fade: 0 at both ends (and beyond), ½ at FADE/2 from either end, 1
/// from FADE to duration − FADE, sin²(π e / 2 FADE) at e from the nearer end.
#[test]
fn the_envelope_fades_in_and_out_on_a_raised_cosine() {
    let e = one_tone(10.0);
    for (t, want) in [
        (0.0, 0.0),
        (10.0, 0.0),
        (-1.0, 0.0),
        (11.0, 0.0),
        (FADE / 2.0, 0.5),
        (10.0 - FADE / 2.0, 0.5),
        (FADE, 1.0),
        (10.0 - FADE, 1.0),
        (5.0, 1.0),
    ] {
        assert!(
            (e.envelope(t) - want).abs() < 1e-12,
            "{t}: {}",
            e.envelope(t)
        );
    }
    for t in [0.3, 0.7, 1.6, 1.99, 8.2, 9.5] {
        let edge = f64::min(t, 10.0 - t);
        let want = (PI * edge / (2.0 * FADE)).sin().powi(2);
        assert!((e.envelope(t) - want).abs() < 1e-12, "{t}");
    }
}

/// The feed-forward is the tones' sum times the envelope; the controller
/// adds −kp·x − kd·ẋ to the cart force only, and says it plays recorded
/// inputs.
#[test]
fn the_controller_is_the_feed_forward_plus_the_pd_on_the_cart() {
    let e = one_tone(10.0);
    let s = State::from_array([0.2, -0.3, 0.4, 1.5, -0.6, 2.5]);
    for t in [0.7, 3.0, 9.1] {
        let env = e.envelope(t);
        let ff = e.feed_forward(t);
        assert!((ff[0] - 2.0 * (3.0 * t + 0.5).cos() * env).abs() < 1e-12);
        assert!((ff[1] - 0.25 * (5.0 * t - 1.0).cos() * env).abs() < 1e-12);
        let out = e.output(t, &s);
        assert!((out.u[0] - (ff[0] - 30.0 * 0.2 - 7.0 * -0.3)).abs() < 1e-12);
        assert_eq!(out.u[1], ff[1]);
        assert_eq!(out.law, Law::RECORDED);
    }
    assert_eq!(e.mode(), ModeId::RECORDED);
}

/// Fails with the error's text.
fn refused(scn: &Scenario, opts: &ExciteOptions) -> String {
    excite(scn, opts).expect_err("refused")
}

/// Options that pass every check: the run then fails on the plant's
/// invalid parameters (the probe that the checks let them through).
fn passes_checks(opts: &ExciteOptions) -> bool {
    let mut scn = bare(8.0);
    scn.params.m0 = -1.0;
    refused(&scn, opts).contains("invalid parameters")
}

#[test]
fn an_excitation_needs_a_control_rate() {
    let e = refused(
        &Preset::Hanging.scenario(),
        &loose(6.0, (0.5, 1.0), [None; 2]),
    );
    assert!(e.contains("--control-rate"), "{e}");
}

/// The duration must exceed both fades (NaN refused).
#[test]
fn the_duration_must_exceed_both_fades() {
    for d in [2.0 * FADE, 1.0, f64::NAN] {
        let e = refused(&bare(8.0), &loose(d, (0.5, 1.0), [None; 2]));
        assert!(
            e.contains(&format!("--duration must exceed 4 s, got {d}")),
            "{e}"
        );
    }
    assert!(passes_checks(&loose(
        2.0 * FADE + 1e-9,
        (0.5, 1.0),
        [None; 2]
    )));
}

/// 0 < low < high < a quarter of the rate (8 Hz: 2 Hz).
#[test]
fn the_band_must_lie_between_zero_and_a_quarter_of_the_rate() {
    for band in [
        (0.0, 1.0),
        (-0.1, 1.0),
        (0.5, 0.5),
        (0.6, 0.5),
        (0.5, 2.0),
        (f64::NAN, 1.0),
        (0.5, f64::NAN),
    ] {
        let e = refused(&bare(8.0), &loose(6.0, band, [None; 2]));
        let want = format!(
            "--band {}:{} Hz: need 0 < low < high < 2 Hz",
            band.0, band.1
        );
        assert!(e.contains(&want), "{e}");
    }
    for band in [(1e-9, 1.0), (0.5, 0.5 + 1e-9), (0.5, 1.999)] {
        assert!(passes_checks(&loose(6.0, band, [None; 2])), "{band:?}");
    }
}

/// A rail the realism refuses is refused with its reason.
#[test]
fn a_bad_rail_is_refused() {
    let opts = ExciteOptions {
        rail: -1.0,
        ..loose(6.0, (0.5, 1.0), [None; 2])
    };
    let e = refused(&bare(8.0), &opts);
    assert!(e.contains("rail half-length must be a positive"), "{e}");
}

/// A 6 s excitation on the `rig` preset (1 kHz, encoders, delay, limits):
/// the peaks asked, a sample from 0 to the end, the commands the
/// feed-forward at each sample with the PD stated, the torque sent as
/// designed, extremes inside the bounds; played from hanging on the plant.
#[test]
fn a_short_excitation_on_the_rig() {
    let rig = Preset::Rig.scenario();
    let opts = ExciteOptions {
        duration: 6.0,
        peak: [Some(5.0), Some(0.5)],
        ..ExciteOptions::default()
    };
    let ex = excite(&rig, &opts).unwrap();
    assert_eq!(ex.peak, [5.0, 0.5]);
    assert_eq!(ex.modes, hanging_modes(&rig.params));
    assert_eq!(ex.pd, (100.0, 40.0));
    let log = &ex.log;
    assert_eq!(log.len(), 6001);
    assert!(log.rates.is_none());
    for (k, t) in log.t.iter().enumerate() {
        assert!((t - k as f64 * 1e-3).abs() < 1e-9, "{k}: {t}");
    }
    let ff = Exciter::new(&opts, [5.0, 0.5], ex.modes);
    let rows = ex.commands.rows();
    assert_eq!(rows.len(), log.len());
    for (k, r) in rows.iter().enumerate() {
        let u = ff.feed_forward(log.t[k]);
        assert_eq!(r[0], log.t[k]);
        assert!(
            (r[1] - u[0]).abs() < 1e-12 && (r[2] - u[1]).abs() < 1e-12,
            "{k}"
        );
        assert!((log.u[1][k] - u[1]).abs() < 1e-12, "{k}");
    }
    assert!(rows.iter().any(|r| r[1].abs() > 2.0) && rows.iter().any(|r| r[2].abs() > 0.2));
    assert_eq!(ex.commands.pd(), Some([100.0, 40.0]));
    let [x, th1, th2] = ex.extremes;
    assert!(x > 1e-3 && x <= 0.4, "{x}");
    assert!(th1 > 1e-2 && th1 <= 1.2, "{th1}");
    assert!(th2 > 1e-2 && th2 <= 1.4, "{th2}");

    // The played run ends at the last command, whatever the base's horizon.
    let long = Scenario {
        t_end: 9.0,
        ..rig.clone()
    };
    assert_eq!(ex.played(&long).t_end, 6.0);
    let played = ex.played(&rig);
    assert_eq!(played.controller, ControllerKind::RECORDED);
    assert_eq!(played.commands.as_deref(), Some(&ex.commands));
    assert_eq!(played.initial, State::hanging());
    assert_eq!(played.t_end, 6.0);
    let back = Scenario {
        controller: rig.controller,
        commands: None,
        initial: rig.initial,
        t_end: rig.t_end,
        ..played
    };
    assert_eq!(back, rig);
}

/// Without a peak asked: 30 % of a limit, else 10 N and 1 N·m.
#[test]
fn the_default_peaks_are_30_percent_of_the_limits() {
    let opts = loose(4.5, (3.0, 3.3), [None; 2]);
    let mut scn = bare(100.0);
    scn.realism.u1_max = Some(100.0);
    let ex = excite(&scn, &opts).unwrap();
    assert!(
        (ex.peak[0] - 30.0).abs() < 1e-12 && ex.peak[1] == 1.0,
        "{:?}",
        ex.peak
    );
    let mut scn = bare(100.0);
    scn.realism.u2_max = Some(5.0);
    let ex = excite(&scn, &opts).unwrap();
    assert!(
        ex.peak[0] == 10.0 && (ex.peak[1] - 1.5).abs() < 1e-12,
        "{:?}",
        ex.peak
    );
}

/// The largest of |x|, |θ1 + π/2| (link 1) and |θ1 + θ2 + π/2| (link 2's
/// absolute angle) over the run: at least the samples', hardly more.
fn check_extremes(ex: &Excitation) {
    let q = &ex.log.q;
    let top = |f: &dyn Fn(usize) -> f64| (0..ex.log.len()).map(f).fold(0.0, f64::max);
    let want = [
        top(&|k| q[0][k].abs()),
        top(&|k| (q[1][k] + FRAC_PI_2).abs()),
        top(&|k| (q[1][k] + q[2][k] + FRAC_PI_2).abs()),
    ];
    for i in 0..3 {
        let e = ex.extremes[i];
        assert!(
            e >= want[i] && e < 1.02 * want[i],
            "{:?} vs {want:?}",
            ex.extremes
        );
    }
}

/// Torque alone, on a swing of link 1 (then of link 2) allowed just under
/// what the asked peak gives: lowered by 0.85 per failed try, as often as
/// it takes.
#[test]
fn a_tight_swing_lowers_the_torque_by_lower_per_try() {
    let opts = loose(4.5, (3.0, 3.3), [Some(0.0), Some(0.3)]);
    let free = excite(&bare(100.0), &opts).unwrap();
    assert_eq!(free.peak, [0.0, 0.3]);
    check_extremes(&free);
    let [_, e1, e2] = free.extremes;
    let tight = ExciteOptions {
        swing: (0.92 * e1, 1.5),
        ..opts
    };
    let ex = excite(&bare(100.0), &tight).unwrap();
    assert_eq!(ex.peak, [0.0, 0.3 * 0.85]);
    let tighter = ExciteOptions {
        swing: (1.5, 0.8 * e2),
        ..opts
    };
    let ex = excite(&bare(100.0), &tighter).unwrap();
    assert_eq!(ex.peak, [0.0, 0.3 * 0.85 * 0.85]);
}

/// Cart force alone, on a rail whose 80 % lies just under the cart's
/// travel at the asked peak: the force lowered once, by 0.85.
#[test]
fn a_tight_rail_lowers_the_cart_force() {
    let opts = loose(4.5, (3.0, 3.3), [Some(20.0), Some(0.0)]);
    let free = excite(&bare(100.0), &opts).unwrap();
    assert_eq!(free.peak, [20.0, 0.0]);
    check_extremes(&free);
    let tight = ExciteOptions {
        rail: 0.92 * free.extremes[0] / 0.8,
        ..opts
    };
    let ex = excite(&bare(100.0), &tight).unwrap();
    assert_eq!(ex.peak, [20.0 * 0.85, 0.0]);
}

/// `p` lowered `n` times, as the message prints it.
fn lowered(p: f64, n: usize) -> String {
    format!("{:.3}", (0..n).fold(p, |p, _| p * 0.85))
}

/// No swing allowed: the torque is lowered on every try (the force not
/// yet), and the error names the bounds, the tries, the last peaks and
/// the last failure.
#[test]
fn after_the_tries_the_error_names_the_last_peaks() {
    let opts = ExciteOptions {
        rail: 0.5,
        swing: (1e-3, 2e-3),
        ..loose(4.5, (3.0, 3.1), [Some(2.0), Some(1000.0)])
    };
    let e = refused(&bare(20.0), &opts);
    let want = format!(
        "inside ±0.4 m, the links within 0.001 and 0.002 rad and the inputs inside their limits after 40 tries (last peaks 2.000 N, {} N·m; at t = ",
        lowered(1000.0, 40)
    );
    assert!(e.contains(&want), "{e}");
    assert!(e.contains("rad from hanging): try a wider --rail"), "{e}");
}

/// A cart force that reaches its limit fails the try (every try after
/// the torque's first): lowered 39 times (of 40 tries).
#[test]
fn a_force_at_its_limit_fails_the_try() {
    let mut scn = bare(20.0);
    scn.realism.u1_max = Some(1.0);
    let e = refused(&scn, &loose(4.5, (3.0, 3.1), [Some(1e6), Some(0.0)]));
    let want = format!(
        "(last peaks {} N, 0.000 N·m; an input reached its limit)",
        lowered(1e6, 39)
    );
    assert!(e.contains(&want), "{e}");
}

/// A torque that reaches its limit fails the try (every try).
#[test]
fn a_torque_at_its_limit_fails_the_try() {
    let mut scn = bare(20.0);
    scn.realism.u2_max = Some(1.0);
    let e = refused(&scn, &loose(4.5, (3.0, 3.1), [Some(0.0), Some(1e6)]));
    let want = format!(
        "(last peaks 0.000 N, {} N·m; an input reached its limit)",
        lowered(1e6, 40)
    );
    assert!(e.contains(&want), "{e}");
}

/// A run the simulation cannot finish (a NaN peak) fails the try.
#[test]
fn a_failed_run_fails_the_try() {
    let e = refused(
        &bare(20.0),
        &loose(4.5, (3.0, 3.1), [Some(0.0), Some(f64::NAN)]),
    );
    assert!(
        e.contains("after 40 tries (last peaks 0.000 N, NaN N·m; the state became non-finite"),
        "{e}"
    );
}
