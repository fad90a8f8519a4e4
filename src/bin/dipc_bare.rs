//! The frame-time baseline in the browser (src/app/bare.rs); built by
//! `.ci/bench` from web/bare.html. Natively an empty shell.

#[cfg(target_arch = "wasm32")]
fn main() {
    dipc::app::bare::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() {}
