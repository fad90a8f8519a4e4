//! The baselines of the frame-time benchmark (issue 26, docs/performance.md):
//! eframe apps set up as the app is (the same eframe, options, canvas and
//! statistics) that repaint every frame, so `web/frame_time.mjs` can time
//! them and the app in the same minute. One draws a label: what eframe
//! itself costs. The other (`?reference`) draws what the yardstick
//! drew with egui's stock widgets: 30 sliders, 20 labels and a plot of four
//! 1200-point lines moving every frame, the cost of such content in egui.

use eframe::egui;
use egui_plot::{Line, Plot, PlotPoints};

use super::view::frame_stats::FrameStats;

/// The reference's sliders, labels, lines and points a line.
const SLIDERS: usize = 30;
const LABELS: usize = 20;
const LINES: usize = 4;
const POINTS: usize = 1200;

/// One label (or the reference), repainted continuously.
#[derive(Default)]
pub struct Bare {
    stats: FrameStats,
    /// The reference's slider values, if it is the reference.
    reference: Option<Vec<f64>>,
}

impl Bare {
    /// The reference content instead of one label.
    pub fn reference() -> Self {
        Self {
            reference: Some((0..SLIDERS).map(|i| i as f64 / SLIDERS as f64).collect()),
            ..Self::default()
        }
    }
}

/// The reference: sliders on the left, labels and the moving plot beside.
fn reference(ui: &mut egui::Ui, values: &mut [f64], frame: u64) {
    egui::Panel::left("reference sliders").show(ui, |ui| {
        for (i, v) in values.iter_mut().enumerate() {
            ui.add(egui::Slider::new(v, 0.0..=1.0).text(format!("slider {i}")));
        }
    });
    egui::CentralPanel::default().show(ui, |ui| {
        for i in 0..LABELS {
            ui.label(format!("label {i}: {:.3}", values[i % SLIDERS]));
        }
        let phase = frame as f64 * 0.05;
        Plot::new("reference plot").show(ui, |p| {
            for k in 0..LINES {
                let pts: PlotPoints = (0..POINTS)
                    .map(|j| {
                        let x = j as f64 / POINTS as f64 * 10.0;
                        [x, (x * (k + 1) as f64 + phase).sin()]
                    })
                    .collect();
                p.line(Line::new(format!("line {k}"), pts));
            }
        });
    });
}

impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.stats.record(frame);
        match &mut self.reference {
            Some(values) => reference(ui, values, self.stats.frames()),
            None => {
                egui::CentralPanel::default().show(ui, |ui| {
                    ui.label("dipc frame-time baseline: an eframe app with one label");
                });
            }
        }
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
                Box::new(|_| {
                    let reference = web_sys::window()
                        .and_then(|w| w.location().search().ok())
                        .is_some_and(|q| q.contains("reference"));
                    Ok(Box::new(if reference {
                        Bare::reference()
                    } else {
                        Bare::default()
                    }))
                }),
            )
            .await;
        if let Err(e) = started {
            log::error!("the baseline could not start: {e:?}");
        }
    });
}
