//! The File menu: exports of the run (CSV, JSON, PNG) and the import of
//! dropped files, with a note of what the last one did. It owns where
//! exports go and the inbox where the browser's asynchronous results land.

use std::sync::{Arc, Mutex};

use eframe::egui;

use super::files::{png, save, scenario_json, trajectory_csv};
use super::session::Session;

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

/// The File menu's state.
pub struct FilesMenu {
    /// What the last export or import did.
    note: Option<String>,
    /// Where native exports go (None: the working directory).
    export_dir: Option<std::path::PathBuf>,
    /// Screenshots and dropped files' contents arrive here (the browser
    /// delivers both asynchronously).
    inbox: Inbox,
}

impl FilesMenu {
    /// Exports go to `export_dir` natively (None: the working directory).
    pub fn new(export_dir: Option<std::path::PathBuf>) -> Self {
        Self {
            note: None,
            export_dir,
            inbox: Inbox::default(),
        }
    }

    /// Export buttons, the hint for importing by drag and drop, and the
    /// last note.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session) {
        ui.menu_button("File", |ui| {
            if ui.button("Export trajectory (CSV)").clicked() {
                let bytes = trajectory_csv(session.live().trace());
                self.note = Some(
                    save(
                        self.export_dir.as_deref(),
                        "dipc-trajectory.csv",
                        "text/csv",
                        &bytes,
                    )
                    .unwrap_or_else(|e| e),
                );
            }
            if ui.button("Export scenario + metrics (JSON)").clicked() {
                let live = session.live();
                let text = scenario_json(&session.shared(), live.metrics(), live.t());
                let dir = self.export_dir.as_deref();
                self.note = Some(
                    save(dir, "dipc-run.json", "application/json", text.as_bytes())
                        .unwrap_or_else(|e| e),
                );
            }
            if ui.button("Export window (PNG)").clicked() {
                let callback = self.inbox.screenshot_callback();
                ui.ctx()
                    .send_viewport_cmd(egui::ViewportCommand::Screenshot(callback));
            }
            ui.label("Import: drop a .json scenario or a .csv trajectory on the window.");
        });
        if let Some(note) = &self.note {
            ui.label(note);
        }
    }

    /// Screenshots to save, and dropped files to load into `session`.
    pub fn receive(&mut self, ctx: &egui::Context, session: &mut Session) {
        for f in ctx.input(|i| i.raw.dropped_files.clone()) {
            self.inbox.read_dropped(f);
        }
        if let Some(image) = self.inbox.take_screenshot() {
            self.note = Some(
                png(&image)
                    .and_then(|bytes| {
                        save(
                            self.export_dir.as_deref(),
                            "dipc-window.png",
                            "image/png",
                            &bytes,
                        )
                    })
                    .unwrap_or_else(|e| e),
            );
        }
        for (name, bytes) in self.inbox.take_files() {
            self.note = Some(match bytes {
                Ok(b) => session.import_file(&name, &b),
                Err(e) => format!("{name}: {e}"),
            });
        }
    }
}
