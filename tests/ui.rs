//! The app, natively, rendered through wgpu on lavapipe (software Vulkan).
#![cfg(all(feature = "app", not(target_arch = "wasm32")))]

use dipc::app::DipcApp;
use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;

fn harness() -> Harness<'static, DipcApp> {
    Harness::builder()
        .with_size(egui::vec2(1000.0, 640.0))
        .wgpu()
        .build_eframe(|cc| DipcApp::new(cc).expect("wgpu render state"))
}

#[test]
fn side_panel_shows_version_backend_and_slider() {
    let mut h = harness();
    h.run();
    h.get_by_label_contains(&format!("dipc v{}", dipc::VERSION));
    let backends = ["Vulkan", "Gl", "Metal", "Dx12", "BrowserWebGpu"];
    assert!(
        backends.iter().any(|b| h
            .query_by_label_contains(&format!("Graphics: {b}"))
            .is_some()),
        "the About line names the wgpu backend"
    );
    let slider = h.get_by_role_and_label(Role::Slider, "cart x");
    let before = slider.accesskit_node().numeric_value().unwrap();
    slider.focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    let after = h
        .get_by_role_and_label(Role::Slider, "cart x")
        .accesskit_node()
        .numeric_value()
        .unwrap();
    assert_ne!(before, after, "the slider moves the cart");
}

#[test]
fn window_snapshot() {
    let mut h = harness();
    h.run();
    h.snapshot("main_window");
}
