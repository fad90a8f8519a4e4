// Starts one of the pool's web workers (src/app/pool.rs): wasm-bindgen's
// no-modules glue for the dipc-worker bin, then its wasm, whose main()
// installs the message handler and posts "ready".
importScripts('./dipc-worker.js');
wasm_bindgen({ module_or_path: './dipc-worker_bg.wasm' });
