//! The rows above and below everything else: the top bar (panel toggles,
//! transport, Push, share link, File) and the timeline under the plots.

pub mod timeline;
pub mod top;
mod transport;
