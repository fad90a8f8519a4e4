//! The app, natively, rendered through wgpu on lavapipe (software Vulkan).
#![cfg(all(feature = "app", not(target_arch = "wasm32")))]

use dipc::app::DipcApp;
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

/// Opens the collapsed sections so every slider is on screen.
fn expand_all(h: &mut Harness<'static, DipcApp>) {
    for section in ["LQR weights", "Initial state"] {
        h.get_by_label(section).click();
        h.run_steps(2);
    }
}

const SLIDERS: [&str; 24] = [
    "m0", "m1", "m2", "l1", "l2", "d1", "d2", "I1", "I2", "g", "k1", "k2", "k3", "α", "q_x",
    "q_xd", "q_th1", "q_th1d", "q_th2", "q_th2d", "r_u1", "r_u2", "speed", "x0",
];

#[test]
fn about_names_version_and_backend() {
    let mut h = harness();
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
    expand_all(&mut h);
    for label in SLIDERS
        .iter()
        .chain(&["xdot0", "th1_0", "th1dot0", "th2_0", "th2dot0"])
    {
        h.get_by_role_and_label(Role::Slider, label);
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
    assert_eq!(h.state().live().controller().gains().k1, after);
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
fn an_invalid_combination_is_flagged_and_not_simulated() {
    let mut h = harness();
    h.run_steps(2);
    // d1 beyond l1: type it into d1's field.
    let d1 = h.get_by_role_and_label(Role::Slider, "d1");
    d1.focus();
    h.run_steps(2);
    for _ in 0..60 {
        h.key_press(egui::Key::ArrowRight);
    }
    h.run_steps(2);
    let reason = h.state().invalid_reason().expect("flagged").to_owned();
    assert!(reason.contains("d1"), "{reason}");
    h.get_by_label_contains("Not simulated: ");
    assert!(h.state().live().controller().gains().k1 > 0.0);
}

#[test]
fn window_snapshot() {
    let mut h = harness();
    // Pause at once so the snapshot shows a fixed instant.
    h.run_steps(2);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    h.snapshot("main_window");
}

#[test]
fn the_sweep_runs_in_chunks_and_shows_a_heat_map() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Sweep").click();
    h.run_steps(2);
    h.get_by_label("Run sweep").click();
    h.run_steps(3);
    // Work is spread over frames: a progress bar and Cancel while it runs.
    h.get_by_label("Cancel");
    for _ in 0..2000 {
        if h.query_by_label("Run sweep").is_some() {
            break;
        }
        h.run_steps(1);
    }
    h.get_by_label("Run sweep");
    h.get_by_label_contains("(blue)");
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
    assert!(ghost.controller().gains().k1 > live.controller().gains().k1);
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
    h.get_by_label("swing-up method").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(10);
    let live = h.state().live();
    assert_eq!(
        live.controller().strategy(),
        dipc::control::Strategy::CartEnergy
    );
    assert!(live.t() > 0.0);
    assert_eq!(live.inputs()[1], 0.0, "cart only while pumping");
    h.get_by_label("E* (upright at rest)");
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
    h.get_by_label("ghost method").click();
    h.run_steps(2);
    h.get_by_label("cart-energy").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "ghost m2").focus();
    h.run_steps(1);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(20);
    let (live, ghost) = (h.state().live(), h.state().ghost().unwrap());
    assert_eq!(
        ghost.controller().strategy(),
        dipc::control::Strategy::CartEnergy
    );
    assert!(ghost.params().m2 > live.params().m2);
    assert_eq!(ghost.t(), live.t());
}

#[test]
fn the_timeline_scrubs_and_continues_from_there() {
    let mut h = harness();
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
    assert!(h.query_by_label("Continue from here").is_none());
}

#[test]
fn push_share_and_defaults_do_what_they_say() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Push").click();
    h.run_steps(10);
    assert!(h.state().live().t() > 0.0);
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
    h.run_steps(2);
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
fn lesson_mode_pauses_at_a_brake_and_explains_it() {
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("The method, live").click();
    h.run_steps(2);
    h.get_by_label("lesson: pause at each brake").click();
    h.run_steps(2);
    h.get_by_label("Defaults").click();
    for _ in 0..200 {
        h.run_steps(1);
        if !h.state().is_playing() {
            break;
        }
    }
    assert!(!h.state().is_playing(), "paused at a brake");
    h.get_by_label_contains("Eq. (19) predicts link 2 loses");
    h.get_by_label("(17) θ̇2(+) after an instant stop");
}

#[test]
fn exports_write_files_and_imports_load_them() {
    let dir = std::env::temp_dir().join(format!("dipc-ui-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Only this test exports; the variable is read when a file is saved.
    std::env::set_var("DIPC_EXPORT_DIR", &dir);
    let mut h = harness();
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
