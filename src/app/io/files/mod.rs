//! Files in and out: the File menu's exports of the run (CSV, JSON, PNG),
//! downloaded in the browser and written to the working directory
//! natively, and the import of files dropped on the window, with a note of
//! what the last one did. It owns where exports go and the inbox where the
//! browser's asynchronous results land.

use eframe::egui;

use crate::app::session::Session;
use crate::sim::share::Shared;

use formats::{png, scenario_json, trajectory_csv, Import};
use inbox::Inbox;

mod formats;
mod inbox;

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
                let trace = session.live().trace();
                let bytes = trajectory_csv(trace);
                self.note = Some(
                    save(
                        self.export_dir.as_deref(),
                        "dipc-trajectory.csv",
                        "text/csv",
                        &bytes,
                    )
                    .map_or_else(|e| e, |saved| saved + &dropped_note(trace)),
                );
            }
            if ui.button("Export scenario + metrics (JSON)").clicked() {
                let live = session.live();
                let text = scenario_json(&session.shared(), live);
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
            ui.label(
                "Import: drop a .json scenario, a .csv trajectory or a rig log (.csv: \
                 t,x,th1,th2,u1,u2) on the window.",
            );
        });
        if let Some(note) = &self.note {
            // One row: a long note is cut at the window's edge, whole on hover.
            ui.add(egui::Label::new(note).truncate())
                .on_hover_text(note);
        }
    }

    /// Screenshots to save, and dropped files to load into `session`; a
    /// refused file's line goes to the session's notice (under the bar,
    /// whole, until dismissed). True if a rig log was fitted (its table is
    /// in Status).
    pub fn receive(&mut self, ctx: &egui::Context, session: &mut Session) -> bool {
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
        let mut fitted = false;
        for (name, bytes) in self.inbox.take_files() {
            let opened = match bytes {
                Ok(b) => open(session, &name, &b),
                Err(e) => Opened::refused(format!("{name}: {e}")),
            };
            fitted |= opened.fitted;
            if opened.refused {
                session.tell(opened.note);
                self.note = None;
            } else {
                self.note = Some(opened.note);
            }
        }
        fitted
    }

    /// What the last export or import did.
    #[cfg(target_arch = "wasm32")]
    pub fn note(&self) -> Option<&str> {
        self.note.as_deref()
    }
}

/// What an exported trajectory lacks: every sample of the run is in it
/// unless the run outgrew the trace's memory budget.
fn dropped_note(trace: &crate::sim::Trace) -> String {
    match trace.iter().next().filter(|_| trace.dropped() > 0) {
        Some(first) => format!(
            " (from t = {:.2} s: the first {} samples of the run were over the \
             {}-sample memory budget and are not in the file)",
            first.t,
            trace.dropped(),
            trace.capacity()
        ),
        None => String::new(),
    }
}

/// Loads a `.json` scenario, replays a `.csv` trajectory or fits a rig
/// log into `session`; returns what happened, or why not (naming the key,
/// or the row and column; a rig log's refusal is `dipc identify`'s line,
/// and then nothing changes).
pub fn open(session: &mut Session, name: &str, bytes: &[u8]) -> Opened {
    match formats::import(name, bytes, Shared::default()) {
        Ok(Import::Scenario(shared, messages)) => {
            session.load_shared(*shared, messages);
            Opened::done(format!("loaded {name}"))
        }
        Ok(Import::Trajectory(rows)) => {
            let n = rows.len();
            session.load_recording(rows);
            Opened::done(format!(
                "replaying {name} ({n} rows) as the ghost, from its first state"
            ))
        }
        Ok(Import::RigLog(log)) => match session.compare_rig_log(name, &log) {
            Ok(rig) => Opened {
                note: format!(
                    "fitted {name} in {:.2} s: the log is the ghost, the fitted model replays \
                     its commands (Status, Rig fit)",
                    rig.seconds
                ),
                refused: false,
                fitted: true,
            },
            Err(e) => Opened::refused(format!("{name}: {e}")),
        },
        Err(e) => Opened::refused(e),
    }
}

/// What opening a file did.
pub struct Opened {
    /// What happened, or why not.
    pub note: String,
    /// The file was refused: nothing changed.
    pub refused: bool,
    /// A rig log was fitted: its table is in Status.
    pub fitted: bool,
}

impl Opened {
    fn done(note: String) -> Self {
        Self {
            note,
            refused: false,
            fitted: false,
        }
    }

    fn refused(why: String) -> Self {
        Self {
            note: why,
            refused: true,
            fitted: false,
        }
    }
}

/// Hands `bytes` to the user as a file called `name`: a download in the
/// browser, a file in `dir` natively (None: the working directory; the
/// native entry passes `$DIPC_EXPORT_DIR`, read once at start-up). Returns
/// where it went.
fn save(
    dir: Option<&std::path::Path>,
    name: &str,
    mime: &str,
    bytes: &[u8],
) -> Result<String, String> {
    #[cfg(target_arch = "wasm32")]
    {
        let _ = dir;
        crate::app::io::page::download(name, mime, bytes).map(|()| format!("downloaded {name}"))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = mime;
        let dir = match dir {
            Some(d) => d.to_path_buf(),
            None => std::env::current_dir().map_err(|e| e.to_string())?,
        };
        let path = dir.join(name);
        std::fs::write(&path, bytes)
            .map(|()| format!("wrote {}", path.display()))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}
