# Sourced by the project's scripts: tool paths and quiet defaults.
export PATH="$PWD/web/node_modules/.bin:$HOME/.cargo/bin:$PATH"
# wgpu on lavapipe wants a writable runtime dir.
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -w "${XDG_RUNTIME_DIR}" ]; then
  export XDG_RUNTIME_DIR="$PWD/target/xdg-runtime"
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
fi
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
