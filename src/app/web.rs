//! Browser entry: starts eframe on the page's canvas and reports failures in
//! the page itself, not only in the console.

use wasm_bindgen::JsCast as _;

const CANVAS_ID: &str = "dipc_canvas";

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
                    Box::new(move |cc| Ok(Box::new(super::DipcApp::with_options(cc, start)?))),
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

/// The page's address without its fragment.
pub fn page_url() -> String {
    web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!(
                "{}{}{}",
                l.origin().ok()?,
                l.pathname().ok()?,
                l.search().ok()?
            ))
        })
        .unwrap_or_default()
}

/// localStorage key of the last scenario (persists across reloads).
const STORED_LINK: &str = "dipc.link";

/// Shows `fragment` in the address bar (replacing, not adding, a history
/// entry) and stores it for the next visit.
pub fn publish_link(fragment: &str) {
    let Some(window) = web_sys::window() else {
        return;
    };
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&wasm_bindgen::JsValue::NULL, "", Some(fragment));
    }
    if let Ok(Some(storage)) = window.local_storage() {
        let _ = storage.set_item(STORED_LINK, fragment);
    }
}

/// The fragment to restore: the address bar's, else the stored one.
fn start_link() -> Option<String> {
    let window = web_sys::window()?;
    let hash = window.location().hash().ok().filter(|h| h.len() > 1);
    hash.or_else(|| window.local_storage().ok()??.get_item(STORED_LINK).ok()?)
}

/// Reads `speed=`, `window=all` and `workers=` from the page's query
/// string.
fn start_options() -> super::StartOptions {
    let mut o = super::StartOptions {
        link: start_link(),
        ..super::StartOptions::default()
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
            // For the browser test of the panic display only.
            Some(("panic-test", "1")) => o.panic_test = true,
            _ => {}
        }
    }
    o
}

/// What the browser tests read each frame as `window.__dipc`.
pub struct Stats<'a> {
    pub frames: u64,
    pub frame_cpu_ms: Option<f64>,
    pub sim_t: f64,
    pub trace_len: usize,
    /// The mode on screen and its caption.
    pub mode: &'a str,
    pub caption: String,
    pub layout: &'a super::Layout,
    /// Rectangles of everything floating over the panels (windows,
    /// drawers, menus, tooltips).
    pub overlays: Vec<eframe::egui::Rect>,
    pub ppp: f32,
    /// The sweep window's last or running sweep.
    pub sweep: Option<super::sweep_panel::SweepStatus>,
}

/// The rectangles of the visible floating layers (not the panels).
pub fn overlay_rects(ctx: &eframe::egui::Context) -> Vec<eframe::egui::Rect> {
    use eframe::egui::Order;
    ctx.memory(|m| {
        m.areas()
            .visible_layer_ids()
            .into_iter()
            .filter(|l| !matches!(l.order, Order::Background))
            .filter_map(|l| m.area_rect(l.id))
            .collect()
    })
}

/// `[x, y, w, h]` in CSS pixels.
fn rect_js(r: eframe::egui::Rect, ppp: f32) -> js_sys::Array {
    let a = js_sys::Array::new();
    for v in [r.left(), r.top(), r.width(), r.height()] {
        a.push(&((v * ppp) as f64).into());
    }
    a
}

/// Removes the loading text on the first frame, and publishes the frame
/// statistics and the layout as `window.__dipc` for the browser tests:
/// `{ frames, frameCpuMs, simT, traceLen, mode, caption, title, captionRect,
/// scene, plots, overlays, sweep }` (rectangles `[x, y, w, h]` in CSS
/// pixels; `sweep`: `{ done, total, seconds, workers, fingerprint }` of the
/// last sweep, `seconds` NaN while it runs).
pub fn publish_stats(s: &Stats<'_>) {
    let Some(window) = web_sys::window() else {
        return;
    };
    if s.frames == 1 {
        if let Some(loading) = window
            .document()
            .and_then(|d| d.get_element_by_id("loading"))
        {
            loading.remove();
        }
    }
    let o = js_sys::Object::new();
    let set = |k: &str, v: &wasm_bindgen::JsValue| {
        let _ = js_sys::Reflect::set(&o, &k.into(), v);
    };
    set("frames", &(s.frames as f64).into());
    set("frameCpuMs", &s.frame_cpu_ms.unwrap_or(f64::NAN).into());
    set("simT", &s.sim_t.into());
    set("traceLen", &(s.trace_len as f64).into());
    set("mode", &s.mode.into());
    set("caption", &s.caption.as_str().into());
    set("title", &rect_js(s.layout.title, s.ppp));
    set("captionRect", &rect_js(s.layout.caption, s.ppp));
    set("scene", &rect_js(s.layout.scene, s.ppp));
    let list = |rects: &[eframe::egui::Rect]| {
        let a = js_sys::Array::new();
        for r in rects {
            a.push(&rect_js(*r, s.ppp));
        }
        a
    };
    set("plots", &list(&s.layout.plots));
    set("overlays", &list(&s.overlays));
    if let Some(w) = &s.sweep {
        let o = js_sys::Object::new();
        let put = |k: &str, v: wasm_bindgen::JsValue| {
            let _ = js_sys::Reflect::set(&o, &k.into(), &v);
        };
        put("done", (w.done as f64).into());
        put("total", (w.total as f64).into());
        put("seconds", w.took.unwrap_or(f64::NAN).into());
        put("workers", (w.workers as f64).into());
        put(
            "fingerprint",
            w.fingerprint.map(|f| format!("{f:016x}")).into(),
        );
        set("sweep", &o);
    }
    let _ = js_sys::Reflect::set(&window, &"__dipc".into(), &o);
}

/// Offers `bytes` as a download called `name` (Blob + a temporary link).
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let err = |e: wasm_bindgen::JsValue| format!("download failed: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(err)?
        .dyn_into()
        .map_err(|_| "not an anchor".to_owned())?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(err)
}
