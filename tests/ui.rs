//! The app, natively, rendered through wgpu on lavapipe (software Vulkan).
#![cfg(all(feature = "app", not(target_arch = "wasm32")))]

use dipc::app::{DipcApp, StartOptions};
use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;

fn harness() -> Harness<'static, DipcApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_eframe(|cc| DipcApp::new(cc).expect("wgpu render state"))
}

/// A share link without its horizon (`t_end`, the time the run reached
/// when the link was made).
fn without_horizon(link: &str) -> String {
    let items: Vec<&str> = link
        .split('&')
        .filter(|i| !i.starts_with("t_end="))
        .collect();
    items.join("&")
}

/// The default harness, the first swing-up played at speed (not guided).
fn unguided() -> Harness<'static, DipcApp> {
    let opts = StartOptions {
        guide: false,
        ..Default::default()
    };
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_eframe(move |cc| DipcApp::with_options(cc, opts).expect("wgpu render state"))
}

/// A harness of the given size, frame time (s) and start-up options.
fn harness_with(size: [f32; 2], step_dt: f32, opts: StartOptions) -> Harness<'static, DipcApp> {
    Harness::builder()
        .with_size(egui::vec2(size[0], size[1]))
        .with_step_dt(step_dt)
        .wgpu()
        .build_eframe(move |cc| DipcApp::with_options(cc, opts).expect("wgpu render state"))
}

/// The value beside `key` in the Status panel's table (the label on the
/// same row, right of the key; the panel is right of the scene).
fn row_value(h: &Harness<'static, DipcApp>, key: &str) -> String {
    let right_of_scene = h.state().layout().scene.right();
    let keys: Vec<_> = h
        .query_all_by_label(key)
        .filter(|n| n.rect().left() > right_of_scene)
        .map(|n| n.rect())
        .collect();
    assert_eq!(keys.len(), 1, "one `{key}` in the Status panel");
    let k = keys[0];
    h.query_all_by_role(Role::Label)
        .filter(|n| {
            let r = n.rect();
            r.left() > k.right() && (r.center().y - k.center().y).abs() < 4.0
        })
        .min_by(|a, b| a.rect().left().total_cmp(&b.rect().left()))
        .and_then(|n| n.value().or_else(|| n.accesskit_node().label()))
        .unwrap_or_else(|| panic!("no value beside {key}"))
}

/// Toggles the sections called `names` (only what is on screen is found).
fn toggle(h: &mut Harness<'static, DipcApp>, names: &[&str]) {
    for section in names {
        h.get_by_label(section).click();
        h.run_steps(2);
    }
}

/// Every row of the parameter table, the swing-up's own gains and the
/// LQR weights, by label (the speed is the top bar's).
fn sliders() -> Vec<&'static str> {
    let own = dipc::control::ControllerKind::SWING_UP.spec().gains[0].names;
    let lqr = dipc::control::GAIN_FIELDS
        .iter()
        .filter(|f| f.name.starts_with("q_") || f.name.starts_with("r_"));
    dipc::model::PARAM_FIELDS
        .iter()
        .map(|f| f.label)
        .chain(
            own.iter()
                .map(|n| dipc::control::Gains::field(n).unwrap().label),
        )
        .chain(lqr.map(|f| f.label))
        .chain(["speed"])
        .collect()
}

#[test]
fn about_names_version_and_backend() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("About").click();
    h.run_steps(2);
    h.get_by_label_contains(&format!("dipc v{}", dipc::VERSION));
    let backends = ["Vulkan", "Gl", "Metal", "Dx12", "BrowserWebGpu"];
    assert!(
        backends.iter().any(|b| h
            .query_by_label_contains(&format!("Graphics: {b}"))
            .is_some()),
        "the About line names the wgpu backend"
    );
}

#[test]
fn every_slider_is_found_by_its_label() {
    let mut h = harness();
    h.run_steps(2);
    toggle(&mut h, &["LQR weights"]);
    let labels = sliders();
    assert!(labels.contains(&"b0") && labels.contains(&"α") && labels.contains(&"R on u2"));
    for label in labels {
        h.get_by_role_and_label(Role::Slider, label);
    }
    // The initial state is below the fold: fold the plant and the weights.
    toggle(&mut h, &["Plant", "LQR weights", "Initial state"]);
    for f in dipc::model::STATE_FIELDS {
        h.get_by_role_and_label(Role::Slider, f.label);
    }
}

fn slider_value(h: &Harness<'static, DipcApp>, label: &str) -> f64 {
    h.get_by_role_and_label(Role::Slider, label)
        .accesskit_node()
        .numeric_value()
        .unwrap()
}

#[test]
fn moving_a_slider_restarts_the_run_with_the_new_value() {
    let mut h = harness();
    h.run_steps(30);
    let t_before = h.state().live().t();
    assert!(t_before > 0.0, "the run plays from the start");
    let before = slider_value(&h, "k1");
    h.get_by_role_and_label(Role::Slider, "k1").focus();
    h.run_steps(2);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(2);
    let after = slider_value(&h, "k1");
    assert!(after > before, "k1 moved: {before} → {after}");
    assert!(h.state().live().t() < t_before, "the run restarted");
    assert_eq!(h.state().live().controller().chosen().gains().k1, after);
}

#[test]
fn pause_stops_simulated_time_and_reset_returns_to_the_start() {
    let mut h = harness();
    h.run_steps(20);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(!h.state().is_playing());
    let t = h.state().live().t();
    h.run_steps(20);
    assert_eq!(h.state().live().t(), t, "paused time stands still");
    h.get_by_label("Step").click();
    h.run_steps(2);
    assert!(h.state().live().t() > t, "a single step advances");
    h.get_by_label("Reset").click();
    h.run_steps(2);
    assert_eq!(h.state().live().t(), 0.0);
    assert_eq!(
        *h.state().live().state(),
        dipc::model::State::paper_initial()
    );
}

#[test]
fn an_invalid_combination_is_flagged_at_its_field_and_the_run_pauses() {
    let mut h = harness();
    h.run_steps(4);
    let d1_before = h.state().scenario().params.d1;
    assert!(h.state().is_playing());
    // d1 beyond l1: type it into d1's field.
    let d1 = h.get_by_role_and_label(Role::Slider, "d1");
    d1.focus();
    h.run_steps(2);
    for _ in 0..60 {
        h.key_press(egui::Key::ArrowRight);
    }
    h.run_steps(2);
    let reason = h.state().invalid_reason().expect("flagged").to_owned();
    assert!(reason.starts_with("d1 = "), "{reason}");
    // At the field: the message sits right under d1's slider.
    let slider = h.get_by_role_and_label(Role::Slider, "d1").rect();
    let note = h.get_by_label(&format!("not simulated: {reason}")).rect();
    assert!(
        note.top() >= slider.bottom() - 1.0 && note.top() - slider.bottom() < 12.0,
        "note {note:?} under slider {slider:?}"
    );
    // Not simulated: the run keeps the last valid scenario, paused.
    // (The keys passed valid values on the way, each simulated at once.)
    let (edited, running) = (h.state().edited().params, h.state().scenario().params);
    assert!(edited.d1 > edited.l1, "{edited:?}");
    assert!(d1_before < running.d1 && running.d1 <= running.l1 && running.d1 < edited.d1);
    assert_eq!(h.state().live().params().d1, running.d1);
    assert!(!h.state().is_playing(), "the stale run pauses");
    let t = h.state().live().t();
    h.run_steps(10);
    assert_eq!(h.state().live().t(), t, "and stays paused");
    // Play does not start the stale run either.
    h.get_by_label("Play").click();
    h.run_steps(2);
    assert!(!h.state().is_playing());
    // A valid value again: simulated and playing.
    h.get_by_role_and_label(Role::Slider, "d1").focus();
    h.run_steps(2);
    for _ in 0..60 {
        h.key_press(egui::Key::ArrowLeft);
    }
    h.run_steps(2);
    assert!(h.state().invalid_reason().is_none());
    assert!(h.state().is_playing());
    assert_eq!(h.state().scenario().params.d1, h.state().edited().params.d1);
}

#[test]
fn window_snapshot() {
    let mut h = harness();
    // Pause at once so the snapshot shows a fixed instant.
    h.run_steps(2);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    // Nothing machine-specific on screen: the graphics adapter and frame
    // timings are in the About section, closed by default.
    for text in ["Graphics:", "Frame CPU", "llvmpipe", "Vulkan"] {
        assert!(
            h.query_by_label_contains(text).is_none(),
            "machine-specific text `{text}` would be in the snapshot"
        );
    }
    // kittest.toml allows a few differing pixels (another Mesa's rasteriser).
    h.snapshot("main_window");
}

#[test]
fn the_sweep_runs_in_the_pool_or_in_frame_chunks_and_shows_a_heat_map() {
    // Rayon's threads (as web workers in the browser), then none: the
    // fallback runs the cells a few per frame on the UI thread.
    for workers in [None, Some(0)] {
        let opts = StartOptions {
            workers,
            ..Default::default()
        };
        let mut h = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
        h.run_steps(2);
        h.get_by_label("Sweep").click();
        h.run_steps(2);
        h.get_by_label("Run sweep").click();
        h.run_steps(3);
        // A progress bar and Cancel while it runs.
        h.get_by_label("Cancel");
        for _ in 0..2000 {
            if h.query_by_label("Run sweep").is_some() {
                break;
            }
            h.run_steps(1);
        }
        h.get_by_label("Run sweep");
        h.get_by_label_contains("(dark purple)");
        let on = if workers == Some(0) {
            "on the page's thread"
        } else {
            "worker"
        };
        h.get_by_label_contains("144 cells in ");
        assert!(
            h.query_all_by_label_contains(on).next().is_some(),
            "the sweep says where it ran ({on})"
        );
    }
}

#[test]
fn a_ghost_run_compares_two_gain_sets_from_the_same_start() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Ghost comparison").click();
    h.run_steps(2);
    h.get_by_label("ghost run").click();
    h.run_steps(2);
    assert!(h.state().ghost().is_some());
    h.get_by_role_and_label(Role::Slider, "ghost k1").focus();
    h.run_steps(1);
    for _ in 0..5 {
        h.key_press(egui::Key::ArrowRight);
    }
    h.run_steps(40);
    let (live, ghost) = (h.state().live(), h.state().ghost().unwrap());
    assert!(ghost.controller().chosen().gains().k1 > live.controller().chosen().gains().k1);
    assert_eq!(ghost.t(), live.t(), "both runs on one clock");
    assert_ne!(
        ghost.state(),
        live.state(),
        "different gains, different motion"
    );
}

#[test]
fn the_controller_choice_runs_the_cart_energy_baseline() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("swing-up controller").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(10);
    let live = h.state().live();
    assert_eq!(
        live.controller().kind(),
        dipc::control::ControllerKind::CART_ENERGY
    );
    assert!(live.t() > 0.0);
    assert_eq!(live.inputs()[1], 0.0, "cart only while pumping");
    h.get_by_label("E* (upright at rest)");
    // The subtitle names the method running (it said impulse-momentum).
    h.get_by_label("cart-energy baseline");
    assert!(h.query_by_label("impulse-momentum swing-up").is_none());
}

#[test]
fn a_realism_toggle_reaches_the_run_and_the_status() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Realism").click();
    h.run_steps(2);
    h.get_by_label("u2 limit").click();
    h.run_steps(4);
    assert_eq!(h.state().scenario().realism.u2_max, Some(15.0));
    h.get_by_label_contains("Realism on: saturation");
}

#[test]
fn a_ghost_can_run_the_baseline_on_other_masses() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Ghost comparison").click();
    h.run_steps(2);
    h.get_by_label("ghost run").click();
    h.run_steps(2);
    h.get_by_label("ghost controller").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "ghost m2").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(20);
    let (live, ghost) = (h.state().live(), h.state().ghost().unwrap());
    assert_eq!(
        ghost.controller().kind(),
        dipc::control::ControllerKind::CART_ENERGY
    );
    assert!(ghost.params().m2 > live.params().m2);
    assert_eq!(ghost.t(), live.t());
}

#[test]
fn the_timeline_scrubs_and_continues_from_there() {
    let mut h = unguided();
    h.run_steps(60);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    let t_live = h.state().live().t();
    assert!(t_live > 0.2);
    h.get_by_role_and_label(Role::Slider, "timeline").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(2);
    assert!(h.state().scrubbed().is_some_and(|t| t < t_live));
    // Back three mode switches: well before the live instant.
    for _ in 0..3 {
        h.get_by_label("|< switch").click();
        h.run_steps(2);
    }
    let at = h.state().scrubbed().expect("scrubbed");
    assert!(at < t_live - 0.2, "{at} vs {t_live}");
    assert!(!h.state().is_playing(), "scrubbing pauses");
    h.get_by_label("Continue from here").click();
    h.run_steps(2);
    let t = h.state().live().t();
    assert!(t < t_live, "the run went back: {t} < {t_live}");
    assert!(h.state().scrubbed().is_none());
    assert!(h.state().is_playing());
    assert!(h
        .get_by_label("Continue from here")
        .accesskit_node()
        .is_disabled());
}

#[test]
fn push_moves_the_run_and_is_marked() {
    // Two identical runs in lockstep; only one is pushed.
    let mut a = unguided();
    let mut b = unguided();
    a.run_steps(3);
    b.run_steps(3);
    // The same clicks (each pointer event is a frame), one on Push.
    a.get_by_label("Push").click();
    b.get_by_label("Double inverted pendulum on a cart").click();
    a.run_steps(6);
    b.run_steps(6);
    let (sa, sb) = (a.state().live(), b.state().live());
    assert_eq!(sa.t(), sb.t(), "same clock");
    let d = sa.state().to_array();
    let e = sb.state().to_array();
    let diff = (0..6).map(|i| (d[i] - e[i]).abs()).fold(0.0, f64::max);
    assert!(diff > 1e-4, "the push changed the state: {diff}");
    let marks = a.state().marks();
    assert_eq!(marks.len(), 1, "{marks:?}");
    assert_eq!(marks[0].kind, "push");
    // The push is the running scenario's (what links and exports carry).
    let pushes = a.state().scenario().perturbations.clone();
    assert!(
        matches!(pushes[..], [dipc::sim::Perturbation::Push { j: 0.05, .. }]),
        "{pushes:?}"
    );
    assert!(b.state().perturbations().is_empty());
}

#[test]
fn the_push_size_is_a_setting_and_the_largest_push_the_balance_takes_is_shown() {
    let mut h = unguided();
    h.run_steps(2);
    h.get_by_label("The balance under a push").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::SpinButton, "Push size")
        .click();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by_role_and_label(Role::SpinButton, "Push size")
        .type_text("0.08");
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    h.get_by_label("Push").click();
    h.run_steps(3);
    let pushes = h.state().scenario().perturbations.clone();
    assert!(
        matches!(pushes[..], [dipc::sim::Perturbation::Push { j: 0.08, .. }]),
        "{pushes:?}"
    );
    // The largest push on tip 2, found off the frame for the scenario
    // without the user's push: the CLI's figure to its resolution.
    let mut line = None;
    for _ in 0..400 {
        h.run_steps(1);
        line = h
            .query_by_label_contains("largest push on tip 2 the balance takes: 0")
            .and_then(|n| n.value());
        if line.is_some() {
            break;
        }
    }
    let line = line.expect("the largest push was found");
    let mut scn = h.state().scenario().clone();
    scn.perturbations.clear();
    let m =
        dipc::study::push_margin::largest_push(&scn, dipc::model::kinematics::Body::Tip2).unwrap();
    assert!(
        line.contains(&format!("{:.2} N·s", m.taken)),
        "{line} vs {m:?}"
    );
}

#[test]
fn the_manoeuvre_table_sets_each_brake_beside_eq_19_and_the_swing_up_replays_slowly() {
    // Tall enough for the table and its zoom below the Status rows.
    let opts = StartOptions {
        guide: false,
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 1000.0], 1.0 / 60.0, opts);
    while h.state().live().t() < 2.0 {
        h.run_steps(10);
    }
    h.get_by_label("The controller, live").click();
    h.run_steps(2);
    h.get_by_label("Manoeuvres: eq. (19) and (22) beside the measured")
        .click();
    h.run_steps(2);
    // The paper's four pumps, each a row; the zoom shows the last brake.
    h.get_by_label("brake ΔE2: eq. 19 / measured J");
    assert_eq!(h.query_all_by_label("pump ccw").count(), 3);
    assert_eq!(h.query_all_by_label("pump cw").count(), 1);
    h.get_by_label_contains("E2 about brake 4");
    h.get_by_label("#1").click();
    h.run_steps(2);
    h.get_by_label_contains("E2 about brake 1 (t = 0.275 s)");
    h.get_by_label("Play the swing-up slowly again").click();
    h.run_steps(2);
    assert!(h.state().live().t() < 0.1, "{}", h.state().live().t());
    assert!(h.state().speed() <= 0.25);
    assert!(h.state().is_playing());
}

#[test]
fn the_status_panels_rows_stay_put_while_lines_come_and_go() {
    // Played, paused, pushed, through every mode of a swing-up and a
    // re-catch: the headers a user clicks never move.
    let mut h = harness_with([1280.0, 800.0], 1.0 / 3.0, StartOptions::default());
    h.run_steps(2);
    let header = |h: &Harness<'static, DipcApp>| h.get_by_label("The controller, live").rect();
    let at = header(&h);
    for k in 0..120 {
        match k {
            30 => h.get_by_label("Pause").click(),
            33 => h.get_by_label("Play").click(),
            60 => h.get_by_label("Push").click(),
            _ => {}
        }
        h.run_steps(1);
        assert_eq!(header(&h), at, "frame {k}, t = {}", h.state().live().t());
    }
}

#[test]
fn copy_link_puts_the_share_link_on_the_clipboard_and_defaults_reset() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "k1").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(2);
    let k1 = h.state().scenario().gains.k1;
    assert!(k1 > 1.0);
    let link = h.state().link();
    assert!(
        link.starts_with("#v1&") && link.contains(&format!("k1={k1}")),
        "{link}"
    );
    h.get_by_label("Copy link").click();
    h.step();
    let copied: Vec<_> = h
        .output()
        .platform_output
        .commands
        .iter()
        .filter_map(|c| match c {
            egui::OutputCommand::CopyText(t) => Some(t.clone()),
            _ => None,
        })
        .collect();
    // The same link, but for its horizon: the time reached, a frame later.
    assert_eq!(
        copied
            .iter()
            .map(|l| without_horizon(l))
            .collect::<Vec<_>>(),
        vec![without_horizon(&link)],
        "the clipboard gets the share link"
    );
    h.get_by_label("Defaults").click();
    h.run_steps(2);
    assert_eq!(h.state().scenario().gains.k1, 1.0);
}

#[test]
fn a_share_link_is_restored_at_start_and_a_bad_one_says_why() {
    let mut shared = dipc::app::share::Shared::default();
    shared.scenario.gains.k1 = 2.5;
    let link = dipc::app::share::encode(&shared);
    let start = |link: String| {
        Harness::builder()
            .with_size(egui::vec2(1280.0, 800.0))
            .wgpu()
            .build_eframe(move |cc| {
                let opts = dipc::app::StartOptions {
                    link: Some(link),
                    ..Default::default()
                };
                DipcApp::with_options(cc, opts).expect("wgpu render state")
            })
    };
    let mut h = start(link);
    h.run_steps(2);
    assert_eq!(h.state().scenario().gains.k1, 2.5);
    assert!(h.state().notice().is_empty());
    let mut h = start("#v7&k1=2".into());
    h.run_steps(2);
    assert_eq!(h.state().scenario().gains.k1, 1.0);
    h.get_by_label_contains("defaults loaded");
    h.get_by_label("Dismiss").click();
    h.run_steps(2);
    assert!(h.state().notice().is_empty());
}

#[test]
fn lesson_mode_pauses_just_before_a_brake_and_explains_it() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("The controller, live").click();
    h.run_steps(2);
    h.get_by_label("lesson: pause before each brake").click();
    h.run_steps(2);
    h.get_by_label("Defaults").click();
    h.run_steps(2);
    if !h.state().is_playing() {
        // The guided first swing-up reached its first brake already.
        h.get_by_label("Play").click();
    }
    for _ in 0..200 {
        h.run_steps(1);
        if !h.state().is_playing() {
            break;
        }
    }
    assert!(!h.state().is_playing(), "paused at a brake");
    // On screen: the instant before the stop, link 1 still turning.
    let shown = h.state().shown();
    assert!(!shown.mode.is_brake(), "paused before the brake, not after");
    assert!(shown.state.th1d.abs() > 0.5, "θ̇1 = {}", shown.state.th1d);
    let trace = h.state().live().trace();
    assert!(
        trace.between(shown.t, shown.t).any(|s| s.mode.is_brake()),
        "a brake starts at the instant shown"
    );
    // The box is sized in its first frame, placed in the next.
    h.run_steps(2);
    let note = h
        .get_by_label_contains("Eq. (19) predicts link 2 loses")
        .rect();
    let layout = h.state().layout();
    let scene = layout.scene;
    assert!(
        scene.contains(note.left_top()),
        "the note is over the scene: {note:?} {scene:?}"
    );
    // It covers neither link: no point of cart–joint 2–tip 2 lies in it.
    let [pivot, joint2, tip2] = layout.bodies;
    for (a, b) in [(pivot, joint2), (joint2, tip2)] {
        for k in 0..=50 {
            let p = a.lerp(b, k as f32 / 50.0);
            assert!(
                !note.contains(p),
                "the note {note:?} covers a link at {p:?}"
            );
        }
    }
    h.get_by_label("(17) θ̇2(+) after an instant stop");
    // Unticking lesson mode takes the note away.
    h.get_by_label("lesson: pause before each brake").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("Eq. (19) predicts").is_none());
}

#[test]
fn at_3_fps_the_first_swing_up_shows_the_brake_caption_and_says_it_is_slowed() {
    let mut h = harness_with([1280.0, 800.0], 1.0 / 3.0, StartOptions::default());
    let (mut brake, mut slowed, mut pump_frames) = (false, false, 0);
    for _ in 0..100 {
        h.run_steps(1);
        brake |= h.query_by_label_contains("brake: link 1 stops").is_some();
        // The top bar's note and Status's line both say so.
        slowed |= h.query_all_by_label_contains("slowed").next().is_some();
        // While guided the view holds on purpose: no achieved speed shown
        // (it read "slowed 0.00×").
        assert!(
            !h.state().is_playing() || h.query_all_by_label_contains("0.00×").next().is_none(),
            "an achieved 0.00× on screen"
        );
        pump_frames += usize::from(h.query_by_label_contains("link 1 pumps energy").is_some());
    }
    assert!(brake, "the brake's caption was on screen");
    assert!(slowed, "the top bar said the view is slowed");
    assert!(
        pump_frames >= 6 * 4,
        "{pump_frames} frames with the pump caption"
    );
    assert_eq!(h.state().shown().mode.as_str(), "lqr", "caught within 33 s");
    assert!(
        h.query_all_by_label_contains("slowed").next().is_none(),
        "and played at speed"
    );
}

#[test]
fn exports_write_files_and_imports_load_them() {
    let dir = std::env::temp_dir().join(format!("dipc-ui-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The directory is an option of the app: no process-wide environment
    // change while other tests (and wgpu) run in parallel.
    let opts = StartOptions {
        export_dir: Some(dir.clone()),
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 0.25, opts);
    h.run_steps(30);
    for item in [
        "Export trajectory (CSV)",
        "Export scenario + metrics (JSON)",
        "Export window (PNG)",
    ] {
        h.get_by_label("File").click();
        h.run_steps(2);
        h.get_by_label(item).click();
        h.run_steps(2);
    }
    h.run_steps(4);
    let png = std::fs::read(dir.join("dipc-window.png")).expect("PNG written");
    assert_eq!(&png[1..4], b"PNG", "a PNG file");
    let csv = std::fs::read(dir.join("dipc-trajectory.csv")).expect("CSV written");
    let json = std::fs::read(dir.join("dipc-run.json")).expect("JSON written");
    assert!(String::from_utf8_lossy(&json).contains("\"version\""));
    // A fresh app replays the CSV as the ghost and loads the JSON's scenario.
    let mut h2 = harness();
    h2.run_steps(2);
    let note = h2.state_mut().import_file("dipc-trajectory.csv", &csv);
    assert!(note.starts_with("replaying"), "{note}");
    assert!(h2.state().recording().is_some_and(|r| r.len() > 10));
    let note = h2.state_mut().import_file("dipc-run.json", &json);
    assert_eq!(note, "loaded dipc-run.json");
    let bad = h2.state_mut().import_file("x.csv", b"t,x\n1,2\n");
    assert!(bad.contains("row 1, column xdot"), "{bad}");
}

#[test]
fn the_status_panel_and_the_caption_follow_the_scrubber() {
    let opts = StartOptions {
        speed: 4.0,
        guide: false,
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 0.25, opts);
    h.run_steps(6);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(h.state().live().t() > 4.0, "{}", h.state().live().t());
    assert_eq!(row_value(&h, "mode"), "lqr");
    // Back to earlier mode switches: every line describes that instant.
    for _ in 0..6 {
        h.get_by_label("|< switch").click();
        h.run_steps(2);
        let t = h.state().scrubbed().expect("scrubbed");
        let s = *h.state().live().trace().at_or_before(t).unwrap();
        assert_eq!(row_value(&h, "t (timeline)"), format!("{:.3} s", s.t));
        assert_eq!(row_value(&h, "mode"), s.mode.as_str());
        assert_eq!(row_value(&h, "E2"), format!("{:.4} J", s.e2));
        let peak = h
            .state()
            .live()
            .trace()
            .between(0.0, s.t)
            .map(|r| r.u[0].abs())
            .fold(0.0, f64::max);
        assert_eq!(row_value(&h, "peak |u1|"), format!("{peak:.1} N"));
        h.get_by_label(&dipc::app::caption(s.mode));
    }
    assert_ne!(row_value(&h, "mode"), "lqr");
    // Back to live: the live instant again.
    h.get_by_label("Live").click();
    h.run_steps(2);
    assert_eq!(row_value(&h, "t"), format!("{:.3} s", h.state().live().t()));
}

#[test]
fn simulated_time_per_wall_second_equals_the_speed_at_6_and_60_fps() {
    for fps in [6.0f32, 60.0] {
        for speed in [0.5, 4.0] {
            let opts = StartOptions {
                speed,
                guide: false,
                ..Default::default()
            };
            let mut h = harness_with([1280.0, 800.0], 1.0 / fps, opts);
            h.run_steps(2);
            let t0 = h.state().live().t();
            let frames = 3 * fps as usize;
            h.run_steps(frames);
            let rate = (h.state().live().t() - t0) / (frames as f64 / fps as f64);
            assert!(
                (rate / speed - 1.0).abs() < 1e-6,
                "{fps} fps at {speed}×: {rate} simulated s per s"
            );
            assert!(h.query_by_label_contains("achieved").is_none());
        }
    }
}

/// Where the top bar's widgets are.
fn top_bar_rects(h: &Harness<'static, DipcApp>, play: &str) -> Vec<egui::Rect> {
    let mut v: Vec<_> = [
        play,
        "Step",
        "Reset",
        "Push",
        "Copy link",
        "Defaults",
        "File",
    ]
    .iter()
    .map(|l| h.get_by_label(l).rect())
    .collect();
    v.push(h.get_by_role_and_label(Role::Slider, "speed").rect());
    v
}

#[test]
fn the_top_bar_and_the_panels_keep_their_places() {
    let mut h = harness();
    h.run_steps(2);
    let before = top_bar_rects(&h, "Pause");
    let scene = h.state().layout().scene;
    let key = h.get_by_label("swing-up controller").rect();
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert_eq!(top_bar_rects(&h, "Play"), before, "Pause → Play");
    h.get_by_label("inputs").click();
    h.run_steps(2);
    h.get_by_label("The controller, live").click();
    h.run_steps(2);
    h.get_by_label("About").click();
    h.run_steps(2);
    assert_eq!(top_bar_rects(&h, "Play"), before, "after the toggles");
    assert_eq!(h.state().layout().scene, scene, "the scene stays put");
    assert_eq!(
        h.get_by_label("swing-up controller").rect(),
        key,
        "the Status panel does not widen"
    );
    h.get_by_label("The controller, live").click();
    h.run_steps(2);
    assert_eq!(h.get_by_label("swing-up controller").rect(), key);
}

#[test]
fn on_a_phone_the_top_bar_is_one_row_and_panels_are_drawers() {
    let mut h = harness_with([390.0, 844.0], 0.25, StartOptions::default());
    h.run_steps(3);
    let rects = ["Menu", "Pause", "Step", "Reset"]
        .map(|l| h.get_by_label(l).rect())
        .to_vec();
    let speed = h.get_by_role_and_label(Role::Slider, "speed").rect();
    for r in rects.iter().chain([&speed]) {
        assert!(
            (r.center().y - rects[0].center().y).abs() < 2.0,
            "one row: {r:?}"
        );
        assert!(r.right() <= 390.0, "inside the screen: {r:?}");
    }
    let scene = h.state().layout().scene;
    assert!(scene.height() > 250.0, "{scene:?}");
    // The plots and their options row stay on the screen (the row did not
    // wrap and pushed the plots 15 px past the right edge).
    for p in &h.state().layout().plots {
        assert!(p.right() <= 390.0, "a plot past the right edge: {p:?}");
    }
    assert!(h.get_by_label("clip ±20").rect().right() <= 390.0);
    h.get_by_label("Menu").click();
    h.run_steps(2);
    h.get_by_label("Parameters").click();
    h.run_steps(3);
    h.get_by_role_and_label(Role::Slider, "m0");
    assert_eq!(
        h.state().layout().scene,
        scene,
        "a drawer does not squeeze the scene"
    );
    h.get_by_label("Close").click();
    h.run_steps(2);
    assert!(h.query_by_role_and_label(Role::Slider, "m0").is_none());
}

#[test]
fn the_cart_energy_method_shows_its_own_gains_only() {
    let mut h = harness();
    h.run_steps(2);
    assert!(h.query_by_role_and_label(Role::Slider, "kd").is_none());
    h.get_by_label("swing-up controller").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(3);
    for gain in ["kx", "kd", "kv margin", "catch angle"] {
        h.get_by_role_and_label(Role::Slider, gain);
    }
    for gain in ["k1", "k2", "k3", "α"] {
        assert!(
            h.query_by_role_and_label(Role::Slider, gain).is_none(),
            "{gain}"
        );
    }
}

#[test]
fn a_spinning_link2_is_shown_as_energy_being_removed() {
    // Link 1 upright at rest, link 2 spinning at 25 rad/s: far above E2T.
    let mut shared = dipc::app::share::Shared::default();
    shared.scenario.initial =
        dipc::model::State::from_array([0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 25.0]);
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
    let mut seen = false;
    for _ in 0..240 {
        h.run_steps(1);
        if h.query_by_label_contains("removing energy").is_some() {
            seen = true;
            break;
        }
    }
    assert!(seen, "the caption never said that energy is being removed");
    assert!(
        h.state().scenario().initial.th2d == 25.0,
        "the spinning start was loaded"
    );
}

#[test]
fn the_recovery_gains_have_sliders_that_reach_the_scenario() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Recovery (after a push)").click();
    h.run_steps(2);
    for label in ["remove gain", "remove margin", "catch rail"] {
        h.get_by_role_and_label(Role::Slider, label);
    }
    assert_eq!(slider_value(&h, "catch rail"), 0.5);
    h.get_by_role_and_label(Role::Slider, "catch rail").focus();
    h.run_steps(2);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(2);
    let after = slider_value(&h, "catch rail");
    assert!(after > 0.5, "catch rail 0.5 -> {after}");
    assert_eq!(
        h.state().live().controller().chosen().gains().catch_rail,
        after
    );
}

#[test]
fn realism_knobs_come_from_the_table_and_a_sampled_one_says_it_needs_a_rate() {
    let mut h = harness();
    h.run_steps(2);
    // Fold the plant so the realism knobs are on screen.
    toggle(&mut h, &["Plant", "Realism"]);
    for f in dipc::control::REALISM_FIELDS {
        h.get_by_role_and_label(Role::CheckBox, f.label);
    }
    // A delay without a control rate: flagged under its slider, not run.
    h.get_by_role_and_label(Role::CheckBox, "input delay")
        .click();
    h.run_steps(3);
    assert_eq!(h.state().edited().realism.delay, Some(1e-3));
    let reason = h.state().invalid_reason().expect("flagged").to_owned();
    assert!(
        reason.starts_with("input delay needs a sampled controller"),
        "{reason}"
    );
    let slider = h.get_by_role_and_label(Role::Slider, "input delay").rect();
    let note = h.get_by_label(&format!("not simulated: {reason}")).rect();
    assert!(note.top() >= slider.bottom() - 1.0 && note.top() - slider.bottom() < 12.0);
    // The control rate on: the run takes both, and k3·T is shown beside it.
    h.get_by_role_and_label(Role::CheckBox, "control rate")
        .click();
    h.run_steps(3);
    assert!(h.state().invalid_reason().is_none());
    let r = h.state().scenario().realism;
    assert_eq!((r.control_rate, r.delay), (Some(1000.0), Some(1e-3)));
    h.get_by_label("k3·T = 1.00 (brake oscillates above 1, unstable above 2)");
    // Off again: the table's clear.
    h.get_by_role_and_label(Role::CheckBox, "input delay")
        .click();
    h.run_steps(3);
    assert_eq!(h.state().scenario().realism.delay, None);
}

/// Picks `name` in the sweep's combo box `combo` ("x axis" or "y axis").
fn pick_axis(h: &mut Harness<'static, DipcApp>, combo: &str, name: &str) {
    h.get_by_label(combo).click();
    h.run_steps(2);
    // The option (not a slider of the same name), maybe below the fold.
    h.query_all_by_label(name)
        .find(|n| n.accesskit_node().role() == Role::Button)
        .unwrap_or_else(|| panic!("{name} offered"))
        .click_accesskit();
    h.run_steps(2);
    // An accessibility click leaves the popup open.
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
}

#[test]
fn a_realism_knob_is_a_sweep_axis_and_the_k3_period_line_is_drawn() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Sweep").click();
    h.run_steps(2);
    h.get_by_label_contains("cells use the live view's realism");
    pick_axis(&mut h, "x axis", "control rate (Hz)");
    pick_axis(&mut h, "y axis", "k3 (1/s)");
    // A 3 × 3 grid: the n fields are the axes' third drag values.
    let axes: Vec<_> = h
        .query_all_by_role(Role::SpinButton)
        .filter(|n| {
            n.value()
                .is_some_and(|v| v.starts_with("from ") || v.starts_with("n "))
        })
        .collect();
    let values: Vec<_> = axes.iter().map(|n| n.value().unwrap()).collect();
    assert_eq!(values, ["from 500", "n 12", "from 500", "n 12"]);
    for n in [&axes[1], &axes[3]] {
        n.set_value_accesskit(3.0);
    }
    drop(axes);
    h.run_steps(2);
    h.get_by_label("Run sweep").click();
    h.run_steps(2);
    h.get_by_label("Cancel");
    for _ in 0..2000 {
        h.run_steps(1);
        if h.query_by_label("Run sweep").is_some() {
            break;
        }
    }
    h.get_by_label_contains("White: k3·T = 2");
}

#[test]
fn the_robustness_window_runs_a_tiny_card_and_loads_its_worst_case() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Robustness").click();
    h.run_steps(2);
    // One criterion, one run a level: five short runs.
    for c in dipc::study::robustness::Criterion::ALL.iter().skip(1) {
        h.get_by_role_and_label(Role::CheckBox, c.label()).click();
        h.run_steps(1);
    }
    h.query_all_by_role(Role::SpinButton)
        .find(|n| n.value().is_some_and(|v| v.starts_with("runs/level ")))
        .expect("runs per level")
        .set_value_accesskit(1.0);
    h.run_steps(2);
    assert!(!h.state().scenario().realism.mismatched());
    h.get_by_label("Run scorecard").click();
    h.run_steps(2);
    for _ in 0..2000 {
        h.run_steps(1);
        if h.query_by_label("Run scorecard").is_some() {
            break;
        }
    }
    h.get_by_label_contains("Total score: ");
    // The default ladders end where the paper's gains fail (their doc):
    // the worst run loads.
    let t = h.state().live().t();
    // It says what it changes: the model criterion's knob, in words.
    h.get_by_label("Load worst case").hover();
    h.run_steps(60);
    h.get_by_label_contains("What it changed: the controller believes");
    h.get_by_label("Load worst case").click();
    h.run_steps(2);
    let scn = h.state().scenario();
    assert!(scn.realism.mismatched(), "the worst run's believed model");
    assert!(h.state().live().t() < t, "the live run restarted");
}

#[test]
fn the_tune_window_searches_shows_the_best_as_the_ghost_and_applies_it() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Tune").click();
    h.run_steps(2);
    // No limits: the paper's gains already qualify, so Apply has a set.
    for label in ["max |u1|", "max |u2|", "max |x|"] {
        h.get_by_role_and_label(Role::CheckBox, label).click();
        h.run_steps(1);
    }
    h.query_all_by_role(Role::SpinButton)
        .find(|n| n.value().is_some_and(|v| v.starts_with("budget ")))
        .expect("budget")
        .set_value_accesskit(12.0);
    h.run_steps(2);
    assert!(h.state().ghost().is_none());
    h.get_by_label("Start").click();
    h.run_steps(2);
    for _ in 0..2000 {
        h.run_steps(1);
        if h.query_by_label("Start").is_some() {
            break;
        }
    }
    h.get_by_label_contains("Best of ");
    h.run_steps(2);
    // The gains found, with their units.
    let line = h.get_by_label_contains("α = ");
    let text = line
        .value()
        .or_else(|| line.accesskit_node().label())
        .unwrap_or_default();
    assert!(text.contains(" 1/s") && text.ends_with(" rad"), "{text}");
    assert!(
        h.state().ghost().is_some(),
        "the best set runs as the ghost"
    );
    let ghost = h.state().ghost_scenario().expect("ghost").gains;
    h.get_by_label("Apply").click();
    h.run_steps(2);
    assert_eq!(
        h.state().scenario().gains,
        ghost,
        "Apply loads the best set"
    );
}

/// Presses the primary button at `at` and moves to `to` in the same frame
/// (a quick drag on a slow machine), or releases it at `at`.
fn press_and_move(h: &Harness<'static, DipcApp>, at: egui::Pos2, to: egui::Pos2) {
    h.event(egui::Event::PointerMoved(at));
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.event(egui::Event::PointerMoved(to));
}

fn release_at(h: &Harness<'static, DipcApp>, at: egui::Pos2) {
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
}

#[test]
fn a_flick_whose_press_and_release_share_a_slow_frame_still_pulls_the_body() {
    use dipc::model::kinematics::Body;
    use dipc::sim::Perturbation;
    let mut shared = dipc::app::share::Shared::default();
    shared.scenario.initial = dipc::model::State::upright();
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        ..Default::default()
    };
    // 3 fps: press on the cart, no hover first, a frame (the browser runs
    // one at once on a press), then the 120-point move and the release
    // together before the next frame (the browser at 2 fps did this).
    let mut h = harness_with([1280.0, 800.0], 1.0 / 3.0, opts);
    h.run_steps(3);
    let cart = h.state().layout().bodies[0] + egui::vec2(0.0, 8.0);
    let to = cart + egui::vec2(120.0, 0.0);
    h.event(egui::Event::PointerButton {
        pos: cart,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(1);
    h.event(egui::Event::PointerMoved(to));
    release_at(&h, to);
    h.run_steps(1);
    assert!(h.state().view_is_auto(), "the flick did not pan the view");
    h.run_steps(2);
    let list = h.state().scenario().perturbations.clone();
    assert!(
        matches!(list[..], [Perturbation::Drag { body: Body::Cart, t0, t1, .. }] if t1 > t0 && t1.is_finite()),
        "one frame's pull of the cart: {list:?}"
    );
}

#[test]
fn a_quick_drag_on_tip_2_grabs_it_and_the_scenario_records_the_drag() {
    use dipc::model::kinematics::Body;
    use dipc::sim::Perturbation;
    // Balancing upright, so tip 2 stays where it was drawn.
    let mut shared = dipc::app::share::Shared::default();
    shared.scenario.initial = dipc::model::State::upright();
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
    h.run_steps(3);
    // Press on tip 2 where it was drawn and move 60 points, all in one frame.
    let tip = h.state().layout().bodies[2];
    let to = tip + egui::vec2(60.0, 0.0);
    press_and_move(&h, tip, to);
    h.run_steps(1);
    assert!(h.state().view_is_auto(), "the grab did not pan the view");
    // Held still: one drag, acting on tip 2, and the Status says so.
    h.run_steps(4);
    let list = h.state().perturbations().to_vec();
    assert!(
        matches!(list[..], [Perturbation::Drag { body: Body::Tip2, t1, .. }] if t1.is_infinite()),
        "{list:?}"
    );
    let hand = h
        .query_all_by_label_contains("hand on tip 2: ")
        .filter_map(|n| n.value().or_else(|| n.accesskit_node().label()))
        .next()
        .expect("the Status names the hand");
    assert!(hand.ends_with(" N"), "{hand}");
    release_at(&h, to);
    h.run_steps(2);
    let list = h.state().scenario().perturbations.clone();
    assert!(
        matches!(list[..], [Perturbation::Drag { body: Body::Tip2, t1, .. }] if t1.is_finite()),
        "released: {list:?}"
    );
    assert!(
        h.state().link().contains("drag=tip2:"),
        "{}",
        h.state().link()
    );
    assert_eq!(h.state().marks()[0].kind, "drag");
    assert!(h.query_by_label_contains("hand on").is_none(), "let go");
    assert!(h.state().view_is_auto());
}

#[test]
fn a_diverged_run_says_so_and_a_valid_change_restarts_it() {
    // Sampled at 400 Hz the brake's k3·T is 2.5: the run blows up at once.
    let mut shared = dipc::app::share::Shared::default();
    shared.scenario.realism.control_rate = Some(400.0);
    shared.speed = 4.0;
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        guide: false,
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
    for _ in 0..40 {
        h.run_steps(1);
        if h.state().live().failure.is_some() {
            break;
        }
    }
    let f = h.state().live().failure.clone().expect("the run diverged");
    h.run_steps(1);
    // The caption (over the scene) names the failure, not the last mode.
    let caption = h.state().layout().caption;
    let said: Vec<_> = h
        .query_all_by_role(Role::Label)
        .filter(|n| caption.contains(n.rect().center()))
        .filter_map(|n| n.value().or_else(|| n.accesskit_node().label()))
        .collect();
    assert!(
        said.len() == 1 && said[0].starts_with("diverged at t = "),
        "{said:?}"
    );
    let msg = f.to_string();
    assert!(
        msg.starts_with("The run diverged at t = 0.3") && msg.contains("exceeded 10 000 rad/s"),
        "{msg}"
    );
    h.get_by_label(&msg);
    assert!(!h.state().is_playing());
    // Any valid change: a new run, playing.
    h.get_by_role_and_label(Role::Slider, "k1").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(2);
    assert!(h.state().live().failure.is_none());
    assert!(h.state().is_playing(), "never paused silently");
    assert!(h.state().live().t() < f.t);
    assert!(h.query_by_label_contains("diverged").is_none());
}

#[test]
fn a_typed_value_applies_on_enter_not_per_keystroke() {
    let mut h = harness();
    h.run_steps(2);
    let before = h.state().scenario().gains.alpha;
    // A click on α's value field edits it as text.
    h.get_by_role_and_label(Role::SpinButton, "α").click();
    h.run_steps(2);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run_steps(1);
    h.get_by_role_and_label(Role::SpinButton, "α")
        .type_text("0.15");
    h.run_steps(3);
    assert_eq!(
        h.state().scenario().gains.alpha,
        before,
        "a half-typed 0.15 (0, 0.1) reached the run"
    );
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().scenario().gains.alpha, 0.15);
}

// ---- Share link and timeline (issue 24, defects 3 and 4) ----

#[test]
fn the_first_drag_on_the_timeline_moves_the_time_to_the_pointer() {
    let mut h = harness();
    h.run_steps(60);
    let rail = h.get_by_role_and_label(Role::Slider, "timeline").rect();
    let t_live = h.state().live().t();
    assert!(t_live > 0.5, "{t_live}");
    let at = |f: f32| egui::pos2(rail.left() + f * rail.width(), rail.center().y);
    // Press at 30 % of the rail and drag to 70 % over a few frames: the
    // press begins the scrub (the row must not re-lay itself out under it).
    h.event(egui::Event::PointerMoved(at(0.3)));
    h.event(egui::Event::PointerButton {
        pos: at(0.3),
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(1);
    for k in 1..=4 {
        h.event(egui::Event::PointerMoved(at(0.3 + 0.1 * k as f32)));
        h.run_steps(1);
    }
    release_at(&h, at(0.7));
    h.run_steps(2);
    let t0 = h.state().live().trace().iter().next().unwrap().t;
    let want = t0 + 0.7 * (t_live - t0);
    let got = h.state().scrubbed().expect("the drag scrubs");
    assert!(
        (got - want).abs() < 0.03 * (t_live - t0),
        "the first drag ended at {got:.3} s, the pointer at {want:.3} s"
    );
    assert_eq!(
        h.get_by_role_and_label(Role::Slider, "timeline").rect(),
        rail,
        "the scrubber kept its place"
    );
}

#[test]
fn after_continue_from_here_the_link_opens_the_same_screen() {
    let mut h = harness();
    h.run_steps(2);
    // A ghost with a larger k1.
    h.get_by_label("Ghost comparison").click();
    h.run_steps(2);
    h.get_by_label("ghost run").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "ghost k1").focus();
    h.run_steps(1);
    for _ in 0..3 {
        h.key_press(egui::Key::ArrowRight);
    }
    h.run_steps(60);
    // Back two mode switches, a smaller k1, and on from there.
    for _ in 0..2 {
        h.get_by_label("|< switch").click();
        h.run_steps(2);
    }
    let at = h.state().scrubbed().expect("scrubbed");
    h.get_by_role_and_label(Role::Slider, "k1").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowLeft);
    h.run_steps(2);
    h.get_by_label("Continue from here").click();
    h.run_steps(2);
    let link = h.state().link();
    assert!(link.contains(&format!("&continue={at}:k1=")), "{link}");
    assert!(link.contains("&ghost=on&ghost.k1="), "{link}");
    let k1 = h.state().scenario().gains.k1;
    let ghost_k1 = h.state().ghost_scenario().unwrap().gains.k1;
    assert!(k1 < 1.0 && ghost_k1 > 1.0, "{k1} {ghost_k1}");

    // The link in a fresh app: the same screen, and the same runs on.
    let opts = StartOptions {
        link: Some(link.clone()),
        ..Default::default()
    };
    let mut fresh = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
    fresh.run_steps(2);
    assert_eq!(slider_value(&fresh, "k1"), slider_value(&h, "k1"));
    assert_eq!(
        without_horizon(&fresh.state().link()),
        without_horizon(&link)
    );
    let later = at + 0.5;
    for app in [&mut h, &mut fresh] {
        while app.state().live().t() < later + 0.1 {
            app.run_steps(5);
        }
    }
    let sample = |app: &Harness<'static, DipcApp>, ghost: bool| {
        let run = if ghost {
            app.state().ghost().expect("a ghost")
        } else {
            app.state().live()
        };
        let s = run.trace().at_or_before(later).unwrap();
        (s.t, s.state, run.controller().chosen().gains().k1)
    };
    assert_eq!(sample(&fresh, false), sample(&h, false), "the live run");
    assert_eq!(sample(&fresh, true), sample(&h, true), "the ghost");
}

// ---- Issue 24, defect 7: the inputs' labels in the scene ----

/// The scene's label beginning `prefix` ("u1 = "): its text and rect.
fn scene_label(h: &Harness<'static, DipcApp>, prefix: &str) -> (String, egui::Rect) {
    let scene = h.state().layout().scene;
    let found: Vec<_> = h
        .query_all_by_label_contains(prefix)
        .filter(|n| scene.contains_rect(n.rect()))
        .map(|n| {
            let text = n.value().or_else(|| n.accesskit_node().label());
            (text.unwrap_or_default(), n.rect())
        })
        .collect();
    assert_eq!(
        found.len(),
        1,
        "one `{prefix}` label in the scene: {found:?}"
    );
    found[0].clone()
}

#[test]
fn the_u1_label_shows_its_sign_clear_of_the_cart_and_the_arrow() {
    use dipc::render::scene::{CART_SIZE, FORCE_ARROW, FORCE_HEAD, FORCE_ROW};
    let mut signs = Vec::new();
    // The paper's start (the cart mid-scene, the label under the arrow)
    // and link 1 leaning either way while balancing (the cart low in the
    // view, the label beside the arrow).
    for lean in [None, Some(0.04), Some(-0.04)] {
        let mut shared = dipc::app::share::Shared::default();
        if let Some(d) = lean {
            shared.scenario.initial = dipc::model::State {
                th1: std::f64::consts::FRAC_PI_2 + d,
                ..dipc::model::State::upright()
            };
        }
        let opts = StartOptions {
            link: Some(dipc::app::share::encode(&shared)),
            ..Default::default()
        };
        let mut h = harness_with([1280.0, 800.0], 1.0 / 60.0, opts);
        h.run_steps(12);
        let u1 = h.state().shown().u[0];
        assert!(u1.abs() > 0.01, "a force to show: {u1}");
        let (text, r) = scene_label(&h, "u1 = ");
        let sign = if u1 < 0.0 { '\u{2212}' } else { '+' };
        assert_eq!(text, format!("u1 = {sign}{:.2} N", u1.abs()));
        signs.push(sign);
        // Clear of the cart's body and of the arrow at its full length,
        // its head included (the drawing's scale from link 1's length).
        let [cart, joint2, _] = h.state().layout().bodies;
        let l1 = h.state().scenario().params.l1 as f32;
        let px = (joint2 - cart).length() / l1;
        let body = egui::Rect::from_center_size(cart, egui::vec2(CART_SIZE.x, CART_SIZE.y) * px);
        let row = cart.y - FORCE_ROW * px;
        let arrow = egui::Rect::from_min_max(
            egui::pos2(cart.x - FORCE_ARROW * px, row - FORCE_HEAD * px),
            egui::pos2(cart.x + FORCE_ARROW * px, row + FORCE_HEAD * px),
        );
        assert!(
            !r.intersects(body),
            "{text} at {r:?} over the cart {body:?}"
        );
        assert!(
            !r.intersects(arrow),
            "{text} at {r:?} over the arrow {arrow:?}"
        );
        let (u2, r2) = scene_label(&h, "u2 = ");
        assert!(u2.ends_with(" N·m") && !r2.intersects(body) && !r2.intersects(arrow));
    }
    assert!(
        signs.contains(&'\u{2212}') && signs.contains(&'+'),
        "{signs:?}"
    );
}

// ---- Issue 24, defects 5, 8, 9, 10: the panels' numbers, bars, widths and names ----

/// The labels in the right panel that are numbers, with their rects.
fn number_labels(h: &Harness<'static, DipcApp>) -> Vec<(String, egui::Rect)> {
    let right_of_scene = h.state().layout().scene.right();
    h.query_all_by_role(Role::Label)
        .filter(|n| n.rect().left() > right_of_scene)
        .filter_map(|n| {
            let text = n.value().or_else(|| n.accesskit_node().label())?;
            text.parse::<f64>().ok().map(|_| (text, n.rect()))
        })
        .collect()
}

#[test]
fn the_heat_maps_ticks_are_round_with_only_the_digits_their_spacing_needs() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Sweep").click();
    h.run_steps(2);
    // y: α over 0.1 … 0.3 in 12 cells (a cell every 0.0182); x: k1 in 2.
    let spins = |h: &Harness<'static, DipcApp>, prefix: &str| -> Vec<String> {
        h.query_all_by_role(Role::SpinButton)
            .filter_map(|n| n.value())
            .filter(|v| v.starts_with(prefix))
            .collect()
    };
    let set = |h: &Harness<'static, DipcApp>, value: &str, to: f64| {
        h.query_all_by_role(Role::SpinButton)
            .find(|n| n.value().is_some_and(|v| v.starts_with(value)))
            .unwrap_or_else(|| panic!("{value}"))
            .set_value_accesskit(to);
    };
    set(&h, "from 0.080", 0.1);
    h.run_steps(2);
    set(&h, "n 12", 2.0);
    h.run_steps(2);
    assert_eq!(spins(&h, "n "), ["n 2", "n 12"]);
    assert!(spins(&h, "from ")[1].starts_with("from 0.10"));
    h.get_by_label("Run sweep").click();
    h.run_steps(4);
    // The y ticks share one right edge (right-aligned left of the map).
    let numbers = number_labels(&h);
    let mut y_ticks: Vec<_> = numbers
        .iter()
        .filter(|(_, r)| {
            let same = |o: &egui::Rect| (o.right() - r.right()).abs() < 0.5;
            numbers.iter().filter(|(_, o)| same(o)).count() >= 3
        })
        .collect();
    y_ticks.sort_by(|a, b| b.1.top().total_cmp(&a.1.top()));
    let y: Vec<&str> = y_ticks.iter().map(|(t, _)| t.as_str()).collect();
    assert_eq!(y, ["0.10", "0.15", "0.20", "0.25", "0.30"], "bottom to top");
    // The x ticks: one row under the map, k1 from 0.5 to 2 every 0.5.
    let row = y_ticks[0].1.bottom();
    let mut x_ticks: Vec<_> = numbers
        .iter()
        .filter(|(_, r)| r.top() > row && r.top() < row + 30.0)
        .collect();
    x_ticks.sort_by(|a, b| a.1.left().total_cmp(&b.1.left()));
    let x: Vec<&str> = x_ticks.iter().map(|(t, _)| t.as_str()).collect();
    assert_eq!(x, ["0.5", "1.0", "1.5", "2.0"]);
    // The axes are named by their labels and units, in the legend too.
    h.get_by_label_contains("x: k1, y: α (rad) (up)");
}

#[test]
fn switching_the_right_panel_never_resizes_the_scene() {
    let mut h = harness();
    h.run_steps(2);
    let scene = h.state().layout().scene;
    for panel in ["Sweep", "Tune", "Robustness", "Status"] {
        h.get_by_label(panel).click();
        h.run_steps(2);
        assert_eq!(h.state().layout().scene, scene, "{panel} open");
    }
}

#[test]
fn a_realism_error_names_the_knobs_by_their_labels() {
    let mut h = harness();
    h.run_steps(2);
    toggle(&mut h, &["Plant", "Realism"]);
    h.get_by_role_and_label(Role::CheckBox, "actuator lag")
        .click();
    h.run_steps(3);
    let reason = h.state().invalid_reason().expect("flagged").to_owned();
    assert!(
        reason.starts_with("actuator lag needs a sampled controller: switch on the control rate"),
        "{reason}"
    );
    let snake = reason
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| w.contains('_'));
    assert_eq!(snake, None, "an internal name in {reason:?}");
    h.get_by_label(&format!("not simulated: {reason}"));
}

#[test]
fn every_parameter_row_fits_the_panel_unclipped() {
    let mut h = harness();
    h.run_steps(2);
    // The baseline's gains (kd's unit J²·s/m², "catch angle") and the
    // ghost's rows are the widest.
    h.get_by_label("swing-up controller").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(4);
    toggle(&mut h, &["Plant", "Ghost comparison"]);
    h.get_by_label("ghost run").click();
    h.run_steps(4);
    // The Parameters panel ends where the central panel's 8-point margin
    // before the scene begins.
    let panel = h.state().layout().scene.left() - 8.0;
    let rows: Vec<_> = h
        .query_all_by_role(Role::Slider)
        .filter(|n| n.rect().left() < panel)
        .map(|n| (n.accesskit_node().label(), n.rect()))
        .collect();
    for label in ["catch angle", "kd", "ghost kd", "ghost m2"] {
        assert!(
            rows.iter().any(|(l, _)| l.as_deref() == Some(label)),
            "{label} shown"
        );
    }
    // A slider's node spans its track; its value and label follow it on
    // the row: every row's label ends inside the panel.
    for label in ["catch angle", "kd", "ghost kd"] {
        let text = h
            .query_all_by_role(Role::Label)
            .filter(|n| n.rect().left() < panel && n.value().as_deref() == Some(label))
            .map(|n| n.rect())
            .next()
            .unwrap_or_else(|| panic!("{label}'s label"));
        assert!(
            text.right() <= panel,
            "{label} clipped: {text:?}, panel ends at {panel}"
        );
    }
}

#[test]
fn no_two_parameter_names_look_alike() {
    let mut h = harness();
    h.run_steps(2);
    let panel = h.state().layout().scene.left();
    let labels: Vec<String> = h
        .query_all_by_role(Role::Slider)
        .filter(|n| n.rect().left() < panel)
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    // The link lengths are ℓ1, ℓ2 beside the inertias I1, I2 (the CLI and
    // JSON keys stay l1, l2).
    for l in ["ℓ1", "ℓ2", "I1", "I2", "d1", "m0"] {
        assert!(labels.iter().any(|x| x == l), "{l} in {labels:?}");
    }
    // In the default proportional font l, I and | are one upright stroke.
    let mut seen = std::collections::HashMap::new();
    for l in &labels {
        let shape: String = l
            .chars()
            .map(|c| if matches!(c, 'l' | 'I' | '|') { 'I' } else { c })
            .collect();
        if let Some(other) = seen.insert(shape, l) {
            panic!("{l} and {other} look alike");
        }
    }
    assert_eq!(dipc::model::Params::field("l1").unwrap().label, "ℓ1");
}

#[test]
fn the_estimate_error_plot_shows_the_observers_error_or_says_how_to_get_one() {
    // The paper's controller reads its sensors directly: the plot says so.
    let mut h = unguided();
    h.run_steps(2);
    h.get_by_label("estimate error").click();
    h.run_steps(2);
    h.get_by_label_contains("No estimate to compare");

    // The rig's observer: its error is drawn, and the samples carry it.
    let shared = dipc::app::share::Shared {
        scenario: dipc::sim::Preset::Rig.scenario(),
        ..Default::default()
    };
    let link = dipc::app::share::encode(&shared);
    let opts = StartOptions {
        link: Some(link),
        guide: false,
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 800.0], 0.25, opts);
    h.run_steps(4);
    h.get_by_label("estimate error").click();
    h.run_steps(4);
    assert!(h.state().scenario().realism.ekf.is_some());
    h.get_by_label_contains("θ1 error (mrad)");
    assert!(h
        .query_by_label_contains("No estimate to compare")
        .is_none());
}

#[test]
fn a_realism_knobs_slider_is_named_by_its_checkbox_and_fits_the_panel() {
    // Tall, so the whole Realism section is on screen to click.
    let mut h = harness_with([1280.0, 1600.0], 1.0 / 60.0, StartOptions::default());
    h.run_steps(2);
    toggle(&mut h, &["Plant", "Swing-up gains", "Realism"]);
    // The longest names and values (a unit of 1/(m·s)²): beside their
    // sliders they ran past the panel's edge.
    let knobs = [
        "cart encoder",
        "cart integral",
        "friction feed-forward",
        "predicted delay",
    ];
    for name in knobs {
        h.get_by_role_and_label(Role::CheckBox, name).click();
        h.run_steps(3);
    }
    let panel = h.state().layout().scene.left() - 8.0;
    for name in knobs {
        let check = h.get_by_role_and_label(Role::CheckBox, name).rect();
        let slider = h.get_by_role_and_label(Role::Slider, name).rect();
        assert!(
            slider.top() > check.top(),
            "{name}: the slider under its checkbox"
        );
        let value = h
            .query_all_by_role(Role::SpinButton)
            .map(|n| n.rect())
            .find(|r| (r.center().y - slider.center().y).abs() < 4.0 && r.left() > slider.right())
            .unwrap_or_else(|| panic!("{name}: its value beside it"));
        assert!(
            value.right() <= panel,
            "{name}'s value clipped: {value:?}, panel ends at {panel}"
        );
        let beside = h
            .query_all_by_role(Role::Label)
            .filter(|n| n.value().as_deref() == Some(name))
            .count();
        assert_eq!(beside, 0, "{name}: no second label beside its slider");
    }
}

/// A file dropped on the window, as the native integration hands it over.
#[derive(Debug)]
struct Dropped {
    path: std::path::PathBuf,
    bytes: Vec<u8>,
}

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.path
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        Ok(self.bytes.clone())
    }
}

/// Drops `bytes` as a file called `name` on the window.
fn drop_file(h: &mut Harness<'static, DipcApp>, name: &str, bytes: &[u8]) {
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped {
            path: name.into(),
            bytes: bytes.to_vec(),
        }));
    h.run_steps(3);
}

/// A bench heavier than the `rig` preset (m0 = 1.43 kg, m2 = 0.08 kg)
/// playing `excite`'s 20 s of commands, logged as the preset logs it: what
/// `dipc simulate --preset rig --param m0=1.43 --param m2=0.08 --inputs
/// EXCITATION --rig-log LOG` writes.
fn rig_log_csv() -> Vec<u8> {
    use dipc::rig::excite::{excite, ExciteOptions};
    let nominal = dipc::sim::Preset::Rig.scenario();
    let opts = ExciteOptions {
        duration: 20.0,
        ..ExciteOptions::default()
    };
    let ex = excite(&nominal, &opts).unwrap();
    let mut played = ex.played(&nominal);
    (played.params.m0, played.params.m2) = (1.43, 0.08);
    let mut sim = played.build_recording(true).unwrap();
    while sim.t() < played.t_end {
        sim.step(played.t_end).unwrap();
    }
    let c = sim.controller();
    let mut out = Vec::new();
    dipc::rig::RigLog::from_readings(c.readings(), c.reads_rates())
        .write(&mut out)
        .unwrap();
    out
}

#[test]
fn a_dropped_rig_log_is_fitted_compared_and_used_as_plant_and_believed_model() {
    use dipc::rig::identify::{identify, FitOptions};
    use dipc::rig::model::{self, Fixes};
    use dipc::rig::{ColumnMap, RigLog};
    let shared = dipc::app::share::Shared {
        scenario: dipc::sim::Preset::Rig.scenario(),
        ..Default::default()
    };
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        guide: false,
        ..Default::default()
    };
    let mut h = harness_with([1280.0, 1000.0], 1.0 / 30.0, opts);
    h.run_steps(4);
    let before = h.state().scenario().clone();
    // A bad log: the CLI's line under the bar, and nothing else changes.
    let bad = b"t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,abc,0,0,0,0\n";
    drop_file(&mut h, "bad.csv", bad);
    let line = "bad.csv: line 3, column `x`: not a number: `abc`";
    h.get_by_label(line);
    assert_eq!(h.state().notice(), [line]);
    assert_eq!(h.state().scenario(), &before);
    assert!(h.state().recording().is_none());
    assert!(h.query_by_label("Rig fit").is_none());

    // A good one: the core's fit in the table, every combination excited.
    let csv = rig_log_csv();
    drop_file(&mut h, "rig.csv", &csv);
    let log = RigLog::read(&csv, &ColumnMap::default()).unwrap();
    let fit = identify(
        &log,
        &FitOptions {
            g: before.params.g,
            delay: before.realism.delay,
            ..FitOptions::default()
        },
    )
    .unwrap();
    h.get_by_label_contains("fitted rig.csv in ");
    h.get_by_label("Rig fit");
    for (i, e) in fit.theta.iter().take(6).enumerate() {
        h.get_by_label(&format!("{:.6}", e.value));
        assert!(fit.excited(i));
    }
    let excited = h
        .query_all_by_label_contains(" %, excited")
        .filter(|n| n.rect().left() > h.state().layout().scene.right())
        .count();
    assert_eq!(excited, 6, "every combination says it is excited");
    // On screen: the log as the ghost, the model replaying its commands.
    assert_eq!(
        h.state().scenario().controller,
        dipc::control::ControllerKind::RECORDED
    );
    assert_eq!(h.state().recording().map(|r| r.len()), Some(log.len()));

    // The button: the scenario from before, with the fit as plant and
    // believed model (the core's `model::apply`), running.
    h.get_by_label("Use as plant and believed model").click();
    h.run_steps(2);
    let id = model::model(&fit, &before.params, &Fixes::default()).unwrap();
    let want = model::apply(&before, &id);
    assert_eq!(h.state().scenario(), &want);
    assert!(h.state().recording().is_none(), "the comparison ended");
    h.get_by_label_contains("In use: ");
    assert!((h.state().scenario().params.m0 - 1.43).abs() < 0.01);
}

/// The planned swing-up, by its id.
fn optimal() -> dipc::control::ControllerKind {
    dipc::control::ControllerKind::parse("optimal").expect("a method")
}

/// The app opened on the link of `shared`, unguided.
fn opened_on(shared: dipc::app::share::Shared) -> Harness<'static, DipcApp> {
    let opts = StartOptions {
        link: Some(dipc::app::share::encode(&shared)),
        guide: false,
        ..Default::default()
    };
    harness_with([1280.0, 800.0], 1.0 / 60.0, opts)
}

/// The paper's pendulum started near the top, link 2 `th2` off: a short
/// plan, quick even in an unoptimised build (each test its own, as plans
/// are kept for the process).
fn near_top(th2: f64) -> dipc::sim::Scenario {
    let mut scn = dipc::sim::Scenario::default();
    scn.initial.th1 = 1.5;
    scn.initial.th2 = th2;
    scn
}

/// Frames, the pool's threads planning between them, until `done`.
fn frames_until(h: &mut Harness<'static, DipcApp>, what: &str, done: impl Fn(&DipcApp) -> bool) {
    for _ in 0..3000 {
        h.step();
        if done(h.state()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    panic!("never: {what}");
}

/// Chooses `method` in the live run's method menu.
fn choose_method(h: &mut Harness<'static, DipcApp>, method: &str) {
    h.get_by_label("swing-up controller").click();
    h.run_steps(2);
    h.get_by_label(method).click();
    h.step();
}

#[test]
fn choosing_optimal_shows_its_plans_progress_then_runs_it() {
    let mut h = opened_on(dipc::app::share::Shared {
        scenario: near_top(0.1),
        ..Default::default()
    });
    h.run_steps(2);
    choose_method(&mut h, "optimal");
    let (done, whose) = h
        .state()
        .planning()
        .expect("the plan is made off the UI thread");
    assert!((0.0..=1.0).contains(&done), "{done}");
    assert_eq!(whose, "the optimal swing-up");
    assert!(!h.state().is_playing(), "the last run waits, paused");
    frames_until(&mut h, "the plan is back", |a| a.planning().is_none());
    assert!(h.state().planned_in().is_some());
    h.run_steps(30);
    let live = h.state().live();
    assert_eq!(live.controller().kind(), optimal());
    assert!(live.t() > 0.0 && h.state().is_playing());
    assert!(h.state().invalid_reason().is_none());
    assert_eq!(row_value(&h, "controller"), "optimal");
}

#[test]
fn a_scenario_without_a_trajectory_says_so_and_keeps_the_last_run() {
    let mut hanging = dipc::sim::Preset::Hanging.scenario();
    hanging.realism.u1_max = Some(2.0);
    hanging.realism.u2_max = Some(0.3);
    let mut h = opened_on(dipc::app::share::Shared {
        scenario: hanging,
        ..Default::default()
    });
    h.run_steps(10);
    let before = h.state().live().t();
    choose_method(&mut h, "optimal");
    frames_until(&mut h, "the plan fails", |a| a.planning().is_none());
    let why = h.state().invalid_reason().expect("the reason is shown");
    assert!(why.starts_with("no trajectory:"), "{why}");
    h.run_steps(10);
    let live = h.state().live();
    assert_eq!(
        live.controller().kind(),
        dipc::control::ControllerKind::SWING_UP
    );
    assert!(!h.state().is_playing());
    assert!(live.t() >= before, "the last run stays on screen");
}

#[test]
fn the_optimal_run_and_the_papers_run_side_by_side_in_status() {
    let scn = near_top(0.11);
    let mut h = opened_on(dipc::app::share::Shared {
        ghost: Some(scn.clone()),
        scenario: scn,
        ..Default::default()
    });
    h.run_steps(2);
    choose_method(&mut h, "optimal");
    assert!(h.state().planning().is_some());
    frames_until(&mut h, "both runs start", |a| {
        a.planning().is_none() && a.live().t() > 1.0
    });
    assert_eq!(row_value(&h, "controller"), "optimal");
    let ghost = h.state().ghost().expect("the ghost runs");
    assert_eq!(
        ghost.controller().kind(),
        dipc::control::ControllerKind::SWING_UP
    );
    for key in [
        "t_lqr",
        "max_abs_u1",
        "max_abs_u2",
        "max_abs_x_swingup",
        "max_abs_x",
        "energy",
    ] {
        let m = dipc::sim::metric_table::named(key);
        let v = row_value(&h, m.label.split(" ∫").next().unwrap());
        assert!(v.ends_with(m.unit) && v != "—", "{key}: {v}");
    }
}
