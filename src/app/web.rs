//! Browser entry: starts eframe on the page's canvas with the page's
//! start-up options, and reports failures in the page itself, not only in
//! the console.

use wasm_bindgen::JsCast as _;

use super::io::page;
use super::{DipcApp, StartOptions};

/// The canvas the page gives eframe (index.html, web/bare.html).
pub(super) const CANVAS_ID: &str = "dipc_canvas";

/// Starts the app on `<canvas id="dipc_canvas">`.
pub fn start() {
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    let start = start_options();
    wasm_bindgen_futures::spawn_local(async move {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let canvas = document
            .get_element_by_id(CANVAS_ID)
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let runner = eframe::WebRunner::new();
        // eframe's own panic handler is installed now; ours runs after it.
        show_panics_in_page();
        let result = match canvas {
            Some(canvas) => runner
                .start(
                    canvas,
                    eframe::WebOptions::default(),
                    Box::new(move |cc| Ok(Box::new(DipcApp::with_options(cc, start)?))),
                )
                .await
                .map_err(|e| format!("{e:?}")),
            None => Err(format!("the page has no <canvas id=\"{CANVAS_ID}\">")),
        };
        // On success the loading text goes with the first painted frame
        // (see `publish_stats`); on failure it gives way to the message.
        if let Err(message) = result {
            if let Some(loading) = document.get_element_by_id("loading") {
                loading.remove();
            }
            log::error!("dipc failed to start: {message}");
            if let Some(error) = document.get_element_by_id("error") {
                error.set_text_content(Some(&format!(
                    "dipc could not start: {message}\n\nIt needs WebAssembly and WebGPU or WebGL2."
                )));
                let _ = error.remove_attribute("hidden");
            }
        }
    });
}

/// After a panic, the page shows the message and a reload button over the
/// (now frozen) canvas; the console still gets eframe's report.
fn show_panics_in_page() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        if let Some(error) = document.get_element_by_id("error") {
            error.set_text_content(Some(&format!(
                "dipc stopped: it panicked ({info}).\n\nThe scenario is in the address bar; reloading restores it."
            )));
            if let Ok(button) = document.create_element("button") {
                button.set_id("reload");
                button.set_text_content(Some("Reload"));
                let _ = button.set_attribute("onclick", "location.reload()");
                let _ = error.append_child(&button);
            }
            let _ = error.remove_attribute("hidden");
        }
    }));
}

/// Reads `speed=`, `window=all`, `workers=` and `guide=0` from the page's query
/// string.
fn start_options() -> StartOptions {
    let mut o = StartOptions {
        link: page::start_link(),
        ..StartOptions::default()
    };
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    for pair in search.trim_start_matches('?').split('&') {
        match pair.split_once('=') {
            Some(("speed", v)) => {
                if let Ok(s) = v.parse::<f64>() {
                    if s.is_finite() {
                        o.speed = s;
                    }
                }
            }
            Some(("window", "all")) => o.whole_run = true,
            Some(("workers", v)) => o.workers = v.parse().ok(),
            Some(("guide", "0")) => o.guide = false,
            // For the browser test of the panic display only.
            Some(("panic-test", "1")) => o.panic_test = true,
            _ => {}
        }
    }
    o
}
