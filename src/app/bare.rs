//! The baseline of the frame-time benchmark (issue 26, docs/performance.md):
//! an eframe app that draws one label and repaints every frame, set up as
//! the app is (the same eframe, options, canvas and statistics), so
//! `web/frame_time.mjs` can time both in the same minute and quote the
//! app's frame CPU as a multiple of what eframe itself costs.

use eframe::egui;

use super::view::frame_stats::FrameStats;

/// One label, repainted continuously.
#[derive(Default)]
pub struct Bare {
    stats: FrameStats,
}

impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.stats.record(frame);
        egui::CentralPanel::default().show(ui, |ui| {
            ui.label("dipc frame-time baseline: an eframe app with one label");
        });
        ui.ctx().request_repaint();
        #[cfg(target_arch = "wasm32")]
        publish(&self.stats);
    }
}

/// `window.__dipc = { frames, frameCpuMs }`, as the app publishes them.
#[cfg(target_arch = "wasm32")]
fn publish(stats: &FrameStats) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let o = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&o, &"frames".into(), &(stats.frames() as f64).into());
    let cpu = stats.median_ms().unwrap_or(f64::NAN);
    let _ = js_sys::Reflect::set(&o, &"frameCpuMs".into(), &cpu.into());
    let _ = js_sys::Reflect::set(&window, &"__dipc".into(), &o);
}

/// Starts the baseline on `<canvas id="dipc_canvas">`.
#[cfg(target_arch = "wasm32")]
pub fn start() {
    use wasm_bindgen::JsCast as _;
    wasm_bindgen_futures::spawn_local(async {
        let Some(canvas) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id(super::web::CANVAS_ID))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            return;
        };
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|_| Ok(Box::<Bare>::default())),
            )
            .await;
        if let Err(e) = started {
            log::error!("the baseline could not start: {e:?}");
        }
    });
}
