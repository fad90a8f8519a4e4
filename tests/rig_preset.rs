//! The `rig` preset (issue 25 item 5, docs/rig.md §5): the bench's realism
//! as the issue gives it, the rig-ready controller on, and what it does
//! from the paper's start over 20 s.

use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Preset};

#[test]
fn the_rig_preset_is_the_bench_with_the_rig_ready_controller() {
    let s = Preset::parse("rig").expect("listed");
    let scn = s.scenario();
    let r = &scn.realism;
    assert_eq!(
        (
            r.control_rate,
            r.enc_counts,
            r.enc_cart,
            r.delay,
            r.u1_max,
            r.u2_max
        ),
        (
            Some(1000.0),
            Some(4096.0),
            Some(2.3e-5),
            Some(1e-3),
            Some(100.0),
            Some(20.0)
        )
    );
    assert_eq!((scn.params.c0, scn.params.b0), (1.0, 2.0));
    assert!(r.dlqr.is_some() && r.integral.is_some() && r.friction_ff.is_some());
    assert!(r.predict_delay == r.delay && r.estimator.is_some());
}

#[test]
fn the_rig_preset_swings_up_once_and_balances_within_counts() {
    let mut scn = Preset::Rig.scenario();
    scn.t_end = 20.0;
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    let mut last = Vec::new();
    run(&mut sim, scn.t_end, &mut m, Rows::Grid(1e-3), |s| {
        if s.t >= 15.0 {
            last.push(s.state.upright_error());
        }
    })
    .unwrap();
    assert_eq!(m.catches.len(), 1, "caught once: {:?}", m.catches);
    let worst = |i: usize| last.iter().map(|e| e[i].abs()).fold(0.0, f64::max);
    eprintln!(
        "last 5 s: |x| {:e} m, |θ1| {:e}, |θ2| {:e} rad, |θ̇1| {:e}, |θ̇2| {:e} rad/s",
        worst(0),
        worst(2),
        worst(4),
        worst(3),
        worst(5)
    );
    // The cart home within 0.1 mm, the links within 5 counts of the top.
    assert!(worst(0) < 1e-4, "{}", worst(0));
    let count = std::f64::consts::TAU / 4096.0;
    assert!(worst(2) < 5.0 * count && worst(4) < 5.0 * count);
}

#[test]
fn the_robust_preset_is_the_paper_pendulum_with_delay_prediction_and_swings_up() {
    let paper = Preset::Paper.scenario();
    let scn = Preset::parse("robust").expect("listed").scenario();
    assert_eq!(scn.params, paper.params, "the paper's plant, unchanged");
    assert_eq!(scn.initial, paper.initial);
    let r = &scn.realism;
    assert_eq!(
        (r.control_rate, r.predict_delay),
        (Some(5000.0), Some(2e-3))
    );
    // Nothing of the plant's imperfection: the scorecard adds that.
    assert!(r.delay.is_none() && r.noise.is_none() && r.u1_max.is_none());
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    run(&mut sim, scn.t_end, &mut m, Rows::Steps, |_| {}).unwrap();
    assert!(m.stabilised(), "the nominal run stabilises: {m:?}");
}

/// The balance point on the encoders' edges (`balance_edge`, docs/rig.md
/// §4): link 1 half a count past the top, link 2 upright, so the counts
/// keep changing while the pendulum balances: over the last 5 s the links
/// sit by the edges, the readings change, and the state is in the 1e-2 box.
#[test]
fn the_rig_balances_on_the_encoders_edges() {
    let mut scn = Preset::Rig.scenario();
    assert!(scn.realism.balance_edge.is_some());
    scn.t_end = 20.0;
    let count = std::f64::consts::TAU / 4096.0;
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    let (mut sum, mut n, mut changes, mut last) = ([0.0; 2], 0.0, 0, None);
    run(&mut sim, scn.t_end, &mut m, Rows::Grid(1e-3), |s| {
        if s.t >= 15.0 {
            let e = s.state.upright_error();
            sum[0] += e[2];
            sum[1] += e[4];
            n += 1.0;
            let read = ((e[2] / count).round(), (e[4] / count).round());
            changes += usize::from(last.is_some_and(|l| l != read));
            last = Some(read);
        }
    })
    .unwrap();
    let mean = [sum[0] / n / count, sum[1] / n / count];
    eprintln!(
        "last 5 s: mean θ1 − π/2 {:.3} and θ2 {:.3} counts, {changes} count changes",
        mean[0], mean[1]
    );
    // Off the cells' centres (0), within a count of the edges (±0.5): the
    // filter's reading of the cell pulls the estimate into the cell the
    // encoder reads, so the links sit on the far side of the edge.
    assert!(
        (mean[0] - 0.5).abs() < 0.5 && (mean[1] + 0.5).abs() < 0.5,
        "{mean:?}"
    );
    assert!(changes >= 20, "{changes}");
    assert!(m.stabilised(), "{m:?}");
}

#[test]
fn balancing_on_an_edge_needs_the_joint_encoders() {
    let mut scn = Preset::Rig.scenario();
    scn.realism.enc_counts = None;
    let Err(e) = scn.build() else {
        panic!("built without joint encoders")
    };
    assert!(e.to_string().contains("encoder"), "{e}");
}
