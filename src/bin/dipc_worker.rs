//! The browser's worker: a web worker running its own wasm instance of the
//! core, answering the app's [`dipc::study::work`] requests one at a time.
//! Trunk builds it beside the app (index.html: `data-type="worker"`) and
//! writes the loader the app starts it from. It has nothing to do
//! natively, where the app runs the same requests on rayon's threads.

#[cfg(target_arch = "wasm32")]
fn main() {
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

    let scope: DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let reply_to = scope.clone();
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| {
        let bytes = js_sys::Uint8Array::new(&e.data()).to_vec();
        // A long request's progress, as strings before its reply.
        let mut progress = |id: u64, done: f64| {
            let msg = JsValue::from_str(&dipc::study::work::progress_message(id, done));
            // The page is gone if this fails: nobody to tell.
            let _ = reply_to.post_message(&msg);
        };
        let reply =
            js_sys::Uint8Array::from(&dipc::study::work::answer_with(&bytes, &mut progress)[..]);
        let transfer = js_sys::Array::of1(&reply.buffer());
        // The page is gone if this fails: nobody to tell.
        let _ = reply_to.post_message_with_transfer(&reply, &transfer);
    });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    // The handler lives as long as the worker.
    on_message.forget();
    let _ = scope.post_message(&JsValue::from_str(dipc::study::work::READY));
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("dipc-worker runs inside the web app (a web worker); natively, use `dipc`.");
    std::process::exit(2);
}
