//! The app's frame CPU natively (issue 26 item 3): the real app at
//! 1280×800 and 60 fps with `?speed=4&window=all`, run until 60 s of
//! history are on screen; then each frame's egui pass (the app's `ui`:
//! simulation, layout, text, plots) and its tessellation are timed apart,
//! and what the frame hands the renderer is counted (meshes, vertices; the
//! WebGL painting grows with both). The browser's figure
//! (`web/frame_time.mjs`) adds that painting and the wasm slowdown; this
//! one finds where the egui part goes, e.g. under `perf record`.
//!
//! `cargo bench --bench frame` (FRAMES=N timed frames, default 600; FPS=F
//! frames a second, default 60: headless Chromium here runs at 3–7, and
//! each frame then simulates 4/F s).
//! egui_kittest builds the app (it makes the wgpu render state the app
//! needs) and plays the warm-up; the timed frames are run on its context
//! with AccessKit off, as in the browser.

use std::collections::BTreeMap;
use std::time::Instant;

use dipc::app::{DipcApp, StartOptions};
use eframe::egui;
use egui::epaint::{ClippedPrimitive, Primitive};
use egui_kittest::Harness;

/// Simulated seconds of history before timing, as `web/frame_time.mjs`.
const HISTORY: f64 = 60.0;
const SIZE: egui::Vec2 = egui::vec2(1280.0, 800.0);

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Meshes, vertices and indices of a frame's primitives.
fn count(prims: &[ClippedPrimitive]) -> (usize, usize, usize) {
    prims
        .iter()
        .fold((0, 0, 0), |(n, v, i), p| match &p.primitive {
            Primitive::Mesh(m) => (n + 1, v + m.vertices.len(), i + m.indices.len()),
            Primitive::Callback(_) => (n, v, i),
        })
}

/// The environment variable `name` as a number, or `default`.
fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let frames = env("FRAMES", 600);
    let dt = 1.0 / env("FPS", 60) as f32;
    let opts = StartOptions {
        speed: 4.0,
        whole_run: true,
        ..StartOptions::default()
    };
    let mut h = Harness::builder()
        .with_size(SIZE)
        .with_step_dt(dt)
        .wgpu()
        .build_eframe(move |cc| DipcApp::with_options(cc, opts).expect("wgpu render state"));
    while h.state().live().t() < HISTORY {
        h.step();
    }
    let ctx = h.ctx.clone();
    let mut app = h.into_state();
    ctx.disable_accesskit();
    let mut frame = eframe::Frame::_new_kittest();
    let mut time = ctx.input(|i| i.time);
    let (mut pass, mut tess) = (Vec::new(), Vec::new());
    let mut last = Vec::new();
    let mut shapes = Vec::new();
    for _ in 0..frames {
        time += f64::from(dt);
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, SIZE)),
            time: Some(time),
            predicted_dt: dt,
            ..Default::default()
        };
        let t = Instant::now();
        let out = ctx.run_ui(input, |ui| eframe::App::ui(&mut app, ui, &mut frame));
        pass.push(t.elapsed().as_secs_f64() * 1e3);
        let t = Instant::now();
        last = ctx.tessellate(out.shapes.clone(), out.pixels_per_point);
        tess.push(t.elapsed().as_secs_f64() * 1e3);
        shapes = out.shapes;
    }
    let (meshes, vertices, indices) = count(&last);
    println!(
        "history {:.1} s ({} samples); {frames} frames: median egui pass {:.3} ms, tessellation {:.3} ms",
        app.live().t(),
        app.live().trace().len(),
        median(pass),
        median(tess)
    );
    println!("last frame: {meshes} meshes, {vertices} vertices, {indices} indices");
    // Which kinds of shape the vertices come from, each tessellated alone.
    let mut kinds: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for s in shapes {
        let kind = format!("{:?}", s.shape);
        let kind = kind.split(['(', ' ', '{']).next().unwrap_or("").to_owned();
        let (_, v, _) = count(&ctx.tessellate(vec![s], 1.0));
        let e = kinds.entry(kind).or_default();
        *e = (e.0 + 1, e.1 + v);
    }
    for (kind, (n, v)) in kinds {
        println!("  {kind}: {n} shapes, {v} vertices");
    }
}
