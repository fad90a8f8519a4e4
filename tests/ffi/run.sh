#!/usr/bin/env bash
# The C ABI end to end: build libdipc (.so and .a) and the CLI, have the CLI
# simulate four runs and write each one's scenario and rig log, then replay
# every log through the ABI (C linked dynamically, C linked statically,
# Python over ctypes) and require the logged commands bit for bit; check the
# error paths once. Everything it writes goes to target/ffi/.
set -euo pipefail
cd "$(dirname "$0")/../.."
export CARGO_PROFILE_DEV_DEBUG=false
source .ci/env.sh

cargo rustc --release --lib --no-default-features --crate-type cdylib --crate-type staticlib
cargo build --release --no-default-features --bin dipc

out=target/ffi
mkdir -p "$out"

# name|simulate flags|expected mode (empty: none required)
runs=(
  "paper1k|--preset paper --control-rate 1000|"
  "rig|--preset rig|"
  "robust|--preset robust|"
  "hold|--preset rig --hold joint2:0.5:2.5 --t-end 8|held"
)

for run in "${runs[@]}"; do
  IFS='|' read -r name flags _ <<<"$run"
  # shellcheck disable=SC2086 # the flags are words on purpose
  target/release/dipc simulate $flags --json "$out/$name.json" --rig-log "$out/$name.csv" --quiet
done

cflags=(-std=c11 -Wall -Wextra -Werror -pedantic -Isrc/ffi)
cc "${cflags[@]}" tests/ffi/replay.c -Ltarget/release -ldipc -lm -o "$out/replay"
cc "${cflags[@]}" tests/ffi/replay.c target/release/libdipc.a -lm -lpthread -ldl \
  -o "$out/replay-static"
cc "${cflags[@]}" tests/ffi/errors.c -Ltarget/release -ldipc -lm -o "$out/errors"
# docs/rig.md's minimal loop, built as a bench would build it.
cc -O2 "${cflags[@]}" tests/ffi/loop.c target/release/libdipc.a -lm -lpthread -ldl -o "$out/loop"

for run in "${runs[@]}"; do
  IFS='|' read -r name _ mode <<<"$run"
  expect=()
  if [ -n "$mode" ]; then expect=(--expect-mode "$mode"); fi
  echo "== $name"
  LD_LIBRARY_PATH=target/release "$out/replay" "$out/$name.json" "$out/$name.csv" "${expect[@]}"
  "$out/replay-static" "$out/$name.json" "$out/$name.csv" "${expect[@]}"
  # dipc.py finds target/release/libdipc.so itself.
  python3 tests/ffi/replay.py "$out/$name.json" "$out/$name.csv" "${expect[@]}"
done

echo "== errors"
LD_LIBRARY_PATH=target/release "$out/errors" "$out/rig.json"

echo "== the minimal loop, 0.2 s"
"$out/loop" "$out/rig.json" 0.2

echo "ffi: ${#runs[@]} runs replayed bit for bit (C dynamic, C static, Python), error paths ok"
