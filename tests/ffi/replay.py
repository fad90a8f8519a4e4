#!/usr/bin/env python3
"""replay.py: replay.c's bit-for-bit check, through dipc.py (ctypes).

    python3 tests/ffi/replay.py SCENARIO.json RIGLOG.csv [--expect-mode NAME]

Feeds each row's readings (x, th1, th2, and the rates when the controller
takes 6) to Controller.step and checks the commands against the row's u1, u2
bit for bit. When the scenario has encoders on all three axes (and so 3
readings), it replays again on a second controller through step_counts: the
log's readings are on the encoders' grids (count * resolution, the
resolutions read from the scenario), so the counts give back the same
readings and must give the same commands.

Exit 0: all matched; 1: a mismatch, a refused call, the expected mode never
seen; 2: usage or a file that cannot be read.
"""

import csv
import json
import math
import struct
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dipc import Controller, DipcError  # noqa: E402


def bits(v):
    """The double's bit pattern: -0.0 and 0.0 differ, as they do in C."""
    return struct.pack("<d", v)


def hexbits(v):
    return "0x" + struct.unpack("<Q", bits(v))[0].to_bytes(8, "big").hex()


def read_log(path, rates):
    """The log's rows as (line, t, readings, u1, u2), columns by header name;
    `#` lines and blank lines skipped (cli.md's rig log)."""
    with open(path, newline="") as f:
        lines = (line for line in f if line.strip() and not line.startswith("#"))
        reader = csv.reader(lines)
        header = next(reader)
        names = ["t", "x", "th1", "th2", "u1", "u2"]
        if rates:
            names += ["xdot", "th1dot", "th2dot"]
        missing = [n for n in names if n not in header]
        if missing:
            sys.exit(f"{path}: no column {', '.join(missing)} (header: {','.join(header)})")
        col = {n: header.index(n) for n in names}
        reading_names = names[1:4] + names[6:]
        rows = []
        for number, fields in enumerate(reader, 1):
            if len(fields) != len(header):
                sys.exit(f"{path}: row {number}: {len(fields)} fields, header has {len(header)}")
            # float() is correctly rounded, and the log is in shortest
            # round-trip form: these are the doubles the simulation wrote.
            v = {n: float(fields[col[n]]) for n in names}
            rows.append((number, v["t"], [v[n] for n in reading_names], v["u1"], v["u2"]))
    if not rows:
        sys.exit(f"{path}: no rows")
    return rows


def grids(scenario_text):
    """The encoders' resolutions (cart m/count, joint rad/count), or None
    unless all three axes have one."""
    doc = json.loads(scenario_text)
    scenario = doc.get("scenario", doc) if isinstance(doc, dict) else {}
    realism = scenario.get("realism") or {}
    cart, counts = realism.get("enc_cart"), realism.get("enc_counts")
    if not cart or not counts:
        return None
    # The simulation's grid: TAU / counts, and 2 * math.pi is TAU exactly.
    return cart, 2.0 * math.pi / counts


def replay(controller, rows, step):
    """Steps through the rows; returns the modes seen, in order. Exits 1 on
    the first mismatch."""
    modes = []
    for number, t, readings, u1, u2 in rows:
        try:
            got = step(controller, t, readings)
        except DipcError as e:
            print(f"row {number}, t={t!r}: {e}", file=sys.stderr)
            sys.exit(1)
        for i, (want, g) in enumerate(((u1, got[0]), (u2, got[1])), 1):
            if bits(want) != bits(g):
                print(f"row {number}, t={t!r}: u{i} mismatch: expected {want:.17g} "
                      f"({hexbits(want)}), got {g:.17g} ({hexbits(g)})", file=sys.stderr)
                sys.exit(1)
        name, _ = controller.mode()
        if name not in modes:
            modes.append(name)
    return modes


def main(argv):
    if len(argv) == 5 and argv[3] == "--expect-mode":
        expect_mode = argv[4]
    elif len(argv) == 3:
        expect_mode = None
    else:
        print(f"usage: {argv[0]} SCENARIO.json RIGLOG.csv [--expect-mode NAME]",
              file=sys.stderr)
        return 2
    try:
        scenario = Path(argv[1]).read_text()
    except OSError as e:
        print(e, file=sys.stderr)
        return 2

    with Controller(scenario) as c:
        rows = read_log(argv[2], c.readings == 6)
        modes = replay(c, rows, lambda c, t, r: c.step(t, r))
    print(f"replay.py: {len(rows)} samples, 0 mismatches, modes: {','.join(modes)}")
    if expect_mode is not None and expect_mode not in modes:
        print(f"replay.py: mode {expect_mode} never seen", file=sys.stderr)
        return 1

    grid = grids(scenario)
    if grid is not None and c.readings == 3:
        res = (grid[0], grid[1], grid[1])
        counted = []
        for number, t, readings, u1, u2 in rows:
            counts = [round(v / r) for v, r in zip(readings, res)]
            # A reading off the grid means the resolutions read here are not
            # the simulation's: a harness problem, not the library's.
            if any(n * r != v for n, r, v in zip(counts, res, readings)):
                print(f"row {number}: readings {readings} are not on the encoder grid {res}",
                      file=sys.stderr)
                return 2
            counted.append((number, t, counts, u1, u2))
        with Controller(scenario) as c2:
            replay(c2, counted, lambda c, t, n: c.step_counts(t, n))
        print(f"replay.py: {len(rows)} samples via step_counts, 0 mismatches")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
