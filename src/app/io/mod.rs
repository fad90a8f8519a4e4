//! What goes in and out of the app: files (exports and dropped imports)
//! and, in the browser, the page around it (its address with the share
//! link, downloads, and what the browser tests read).

pub mod files;
#[cfg(target_arch = "wasm32")]
pub mod page;
