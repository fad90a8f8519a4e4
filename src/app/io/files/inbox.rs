//! Where the browser's asynchronous results land until the next frame:
//! screenshots for the PNG export, and the contents of dropped files.

use std::sync::{Arc, Mutex};

use eframe::egui;

/// A file's name and contents (or why it could not be read).
pub type Received = (String, Result<Vec<u8>, String>);

/// Where asynchronous results land until the next frame picks them up:
/// screenshots, and the contents of dropped files.
#[derive(Default)]
pub struct Inbox {
    shot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    files: Arc<Mutex<Vec<Received>>>,
}

impl Inbox {
    /// A callback for `ViewportCommand::Screenshot` that fills this inbox.
    pub fn screenshot_callback(&self) -> egui::ScreenshotCallback {
        let slot = Arc::clone(&self.shot);
        egui::ScreenshotCallback::new(move |image| {
            if let Ok(mut s) = slot.lock() {
                *s = Some(image);
            }
        })
    }

    /// The screenshot taken since the last call, if any.
    pub fn take_screenshot(&self) -> Option<Arc<egui::ColorImage>> {
        self.shot.lock().ok()?.take()
    }

    /// Starts reading a dropped file (at once natively, asynchronously in
    /// the browser).
    pub fn read_dropped(&self, f: Arc<dyn egui::DroppedFile + Send + Sync>) {
        let name = f.path().file_name().map_or_else(
            || f.path().display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        #[cfg(not(target_arch = "wasm32"))]
        if let Ok(mut v) = self.files.lock() {
            v.push((name, f.bytes()));
        }
        #[cfg(target_arch = "wasm32")]
        let files = Arc::clone(&self.files);
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_futures::spawn_local(async move {
            let bytes = f.bytes_async().await;
            if let Ok(mut v) = files.lock() {
                v.push((name, bytes));
            }
        });
    }

    /// The dropped files read since the last call.
    pub fn take_files(&self) -> Vec<Received> {
        self.files
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default()
    }
}
