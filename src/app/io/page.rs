//! The browser page around the app: its address (the share link in the
//! fragment, kept in localStorage too), downloads, and `window.__dipc`,
//! what the browser tests read each frame.

use wasm_bindgen::JsCast as _;

use crate::app::pool::batch::Status;
use crate::app::view::Layout;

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
pub fn start_link() -> Option<String> {
    let window = web_sys::window()?;
    let hash = window.location().hash().ok().filter(|h| h.len() > 1);
    hash.or_else(|| window.local_storage().ok()??.get_item(STORED_LINK).ok()?)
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
    pub layout: &'a Layout,
    /// Rectangles of everything floating over the panels (windows,
    /// drawers, menus, tooltips).
    pub overlays: Vec<eframe::egui::Rect>,
    pub ppp: f32,
    /// The sweep window's last or running sweep.
    pub sweep: Option<Status>,
    /// The robustness window's last or running scorecard.
    pub robustness: Option<Status>,
    /// The Tune window's last or running search.
    pub tune: Option<Status>,
    /// What the last export or import did (the File menu's note).
    pub file_note: Option<&'a str>,
    /// What a link or a file could not restore (the line under the bar).
    pub notice: &'a [String],
    /// The last rig log's fit: its wall time (s), and whether it is still
    /// being compared (not yet in use).
    pub rig_fit: Option<(f64, bool)>,
    /// While a start waits for its method's plan, how far it is (0–1).
    pub planning: Option<f64>,
    /// Wall time (s) the last start waited for its plan.
    pub planned_in: Option<f64>,
    /// Why the edited scenario is not simulated (a plan's `no trajectory: …`).
    pub invalid: Option<&'a str>,
    /// The ghost run's method and simulated time, if a ghost runs.
    pub ghost: Option<(&'a str, f64)>,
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
/// scene, plots, overlays, bodies, sweep, robustness, tune, fileNote,
/// notice, rigFit, planning, plannedIn, invalid, ghost }` (rectangles
/// `[x, y, w, h]` and the cart's, joint 2's and tip 2's `[x, y]` in CSS
/// pixels; `sweep`: `{ done, total, seconds, workers, fingerprint }` of the
/// last sweep, `seconds` NaN while it runs; `robustness` and `tune`: `{
/// done, total, seconds, workers, summary }` of the last scorecard (jobs)
/// and search (parts), `summary` what `dipc robustness` and `dipc tune`
/// print of the result, once done; `fileNote` the File menu's note,
/// `notice` the line under the bar (a link's or a refused file's);
/// `rigFit`: `{ seconds, comparing }` of the last rig log's fit;
/// `planning` how far the plan a start waits for is, else null;
/// `plannedIn` the seconds the last start waited for its plan; `invalid`
/// why the edited scenario is not simulated, else null; `ghost`: `{
/// method, simT }` of the ghost run, else absent).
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
    let bodies = js_sys::Array::new();
    for b in s.layout.bodies {
        let xy = js_sys::Array::new();
        xy.push(&f64::from(b.x * s.ppp).into());
        xy.push(&f64::from(b.y * s.ppp).into());
        bodies.push(&xy);
    }
    set("bodies", &bodies);
    if let Some(w) = &s.sweep {
        let o = progress(w.done, w.total, w.took, w.workers);
        let _ = js_sys::Reflect::set(&o, &"fingerprint".into(), &w.summary.as_deref().into());
        set("sweep", &o);
    }
    for (key, w) in [("robustness", &s.robustness), ("tune", &s.tune)] {
        let Some(w) = w else { continue };
        let o = progress(w.done, w.total, w.took, w.workers);
        let _ = js_sys::Reflect::set(&o, &"summary".into(), &w.summary.as_deref().into());
        set(key, &o);
    }
    if let Some(note) = s.file_note {
        set("fileNote", &note.into());
    }
    set("notice", &s.notice.join("; ").into());
    if let Some((seconds, comparing)) = s.rig_fit {
        let r = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&r, &"seconds".into(), &seconds.into());
        let _ = js_sys::Reflect::set(&r, &"comparing".into(), &comparing.into());
        set("rigFit", &r);
    }
    set("planning", &s.planning.into());
    set("plannedIn", &s.planned_in.into());
    set("invalid", &s.invalid.into());
    if let Some((method, t)) = s.ghost {
        let g = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&g, &"method".into(), &method.into());
        let _ = js_sys::Reflect::set(&g, &"simT".into(), &t.into());
        set("ghost", &g);
    }
    let _ = js_sys::Reflect::set(&window, &"__dipc".into(), &o);
}

/// A run's progress as the browser tests read it: `{ done, total,
/// seconds, workers }`, `seconds` NaN while it runs.
fn progress(done: usize, total: usize, took: Option<f64>, workers: usize) -> js_sys::Object {
    let o = js_sys::Object::new();
    for (k, v) in [
        ("done", done as f64),
        ("total", total as f64),
        ("seconds", took.unwrap_or(f64::NAN)),
        ("workers", workers as f64),
    ] {
        let _ = js_sys::Reflect::set(&o, &k.into(), &v.into());
    }
    o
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
