//! What the app's "Continue from here" relies on, checked in the core alone
//! (issue 41): a schedule of gain changes run by `run_scheduled` is the
//! manual run (step to each instant, set the gains, go on) step for step,
//! bit for bit; a run cloned mid-way (the app's snapshot) goes on exactly as
//! the original does; on the paper's plant and on the sampled rig, with a
//! push in the run.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::sim::run::Rows;
use dipc::sim::schedule::run_scheduled;
use dipc::sim::share::Resume;
use dipc::sim::{Metrics, Perturbation, Preset, Run, Sample, Scenario};

/// The scenario with a push at 0.5 s, to `t_end`.
fn pushed(preset: Preset, t_end: f64) -> Scenario {
    Scenario {
        t_end,
        perturbations: vec![Perturbation::parse("push", "tip2:0.5:0.02").unwrap()],
        ..preset.scenario()
    }
}

/// Gains changed at 1.2 s (k1) and 2.9 s (k2).
fn resumes(scn: &Scenario) -> Vec<Resume> {
    let mut first = scn.gains;
    first.k1 = 2.0;
    let mut second = first;
    second.k2 = 1.5;
    vec![
        Resume {
            t: 1.2,
            gains: first,
        },
        Resume {
            t: 2.9,
            gains: second,
        },
    ]
}

/// Steps `sim` to `until`, keeping each step's end.
fn step_to(sim: &mut Run, until: f64, out: &mut Vec<Sample>) {
    while sim.t() < until {
        sim.step(until).unwrap();
        out.push(sim.sample());
    }
}

#[test]
fn a_schedule_of_continues_is_the_manual_run_bit_for_bit() {
    for preset in [Preset::Paper, Preset::Rig] {
        let scn = pushed(preset, 4.0);
        let plan = resumes(&scn);
        let mut rows = Vec::new();
        let mut sim = scn.build().unwrap();
        let mut metrics = Metrics::new(scn.peak_dt);
        run_scheduled(&mut sim, scn.t_end, &plan, &mut metrics, Rows::Steps, |s| {
            rows.push(*s)
        })
        .unwrap();
        let mut manual = scn.build().unwrap();
        let mut steps = Vec::new();
        for r in &plan {
            step_to(&mut manual, r.t, &mut steps);
            assert_eq!(manual.t(), r.t, "a step ends at the continue");
            manual
                .modify_controller(|c| c.inner.set_gains(r.gains))
                .unwrap();
        }
        step_to(&mut manual, scn.t_end, &mut steps);
        assert!(steps.len() > 500, "{preset:?}: {} steps", steps.len());
        for s in &steps {
            assert!(
                rows.contains(s),
                "{preset:?}: the manual run's {s:?} is not the schedule's"
            );
        }
        assert_eq!(rows.last(), steps.last(), "{preset:?}");
        assert_eq!(manual.state(), sim.state());
        // The gains changed the run: the schedule is not the plain run.
        let mut plain = scn.build().unwrap();
        let mut unchanged = Vec::new();
        step_to(&mut plain, scn.t_end, &mut unchanged);
        assert_ne!(
            plain.state(),
            sim.state(),
            "{preset:?}: k1, k2 changed nothing"
        );
    }
}

#[test]
fn a_run_cloned_mid_way_goes_on_as_the_original() {
    for preset in [Preset::Paper, Preset::Rig] {
        let scn = pushed(preset, 3.0);
        // Cloned mid-pump, inside the push, and while LQR balances.
        for at in [0.3, 0.505, 2.2] {
            let mut sim = scn.build().unwrap();
            step_to(&mut sim, at, &mut Vec::new());
            let mut copy = sim.clone();
            let (mut a, mut b) = (Vec::new(), Vec::new());
            step_to(&mut sim, scn.t_end, &mut a);
            step_to(&mut copy, scn.t_end, &mut b);
            assert!(a.len() > 20, "{preset:?}: {} steps", a.len());
            assert_eq!(a, b, "{preset:?}: cloned at {at} s");
        }
    }
}

#[test]
fn a_continue_at_or_after_the_horizon_is_never_reached() {
    let scn = pushed(Preset::Paper, 1.0);
    let mut bad = scn.gains;
    bad.k1 = -1.0;
    for t in [1.0, 1.5] {
        let mut sim = scn.build().unwrap();
        let mut metrics = Metrics::new(scn.peak_dt);
        let plan = [Resume { t, gains: bad }];
        run_scheduled(
            &mut sim,
            scn.t_end,
            &plan,
            &mut metrics,
            Rows::Steps,
            |_| {},
        )
        .unwrap_or_else(|e| panic!("a continue at {t} s was applied: {e}"));
        assert_eq!(sim.t(), 1.0);
    }
    // Before it, the same gains are refused at their instant.
    let mut sim = scn.build().unwrap();
    let plan = [Resume { t: 0.5, gains: bad }];
    let e = run_scheduled(
        &mut sim,
        scn.t_end,
        &plan,
        &mut Metrics::new(scn.peak_dt),
        Rows::Steps,
        |_| {},
    );
    assert!(e.is_err_and(|e| e.to_string().contains("the continue at 0.5 s")));
}
