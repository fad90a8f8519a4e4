//! Native and web entry points of the dipc app (the eframe_template split).

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    // Read once here, before any thread starts: exports go to
    // $DIPC_EXPORT_DIR (default: the working directory).
    // A panic is logged (with the default report on stderr as well).
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        log::error!("dipc panicked: {info}");
        default(info);
    }));
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: eframe::egui::ViewportBuilder::default()
            .with_title("dipc — double inverted pendulum on a cart")
            .with_inner_size([1200.0, 760.0])
            .with_min_inner_size([360.0, 320.0]),
        ..Default::default()
    };
    eframe::run_native(
        "dipc",
        options,
        Box::new(|cc| {
            let start = dipc::app::StartOptions {
                export_dir: std::env::var_os("DIPC_EXPORT_DIR").map(Into::into),
                ..Default::default()
            };
            Ok(Box::new(dipc::app::DipcApp::with_options(cc, start)?))
        }),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {
    dipc::app::web::start();
}
