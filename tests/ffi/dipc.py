"""dipc.py: the sampled controller of a dipc scenario, from Python (ctypes).

A thin wrapper over the C ABI in src/ffi/dipc.h, standard library only, usable
as is in a rig loop:

    from dipc import Controller
    with Controller(open("run.json").read()) as c:
        print(c.readings, c.period)
        while running:
            u1, u2 = c.step(t, (x, th1, th2))      # or c.step_counts(t, counts)
            name, reason = c.mode()

Every call that the library refuses raises DipcError(status, message). The
library is DIPC_LIB if set, else target/release/libdipc.so of the repository
this file sits in (tests/ffi/dipc.py -> the repository root).
"""

import ctypes
import os
from pathlib import Path

OK, BAD_ARGUMENT, BAD_SCENARIO, BAD_READING, BAD_HANDLE, FAILED = range(6)
STATUS_NAMES = {
    OK: "DIPC_OK",
    BAD_ARGUMENT: "DIPC_BAD_ARGUMENT",
    BAD_SCENARIO: "DIPC_BAD_SCENARIO",
    BAD_READING: "DIPC_BAD_READING",
    BAD_HANDLE: "DIPC_BAD_HANDLE",
    FAILED: "DIPC_FAILED",
}


class DipcError(Exception):
    """A call the library refused: its dipc_status and dipc_last_error."""

    def __init__(self, status, message):
        super().__init__(f"{STATUS_NAMES.get(status, status)}: {message}")
        self.status = status
        self.message = message


def default_lib_path():
    env = os.environ.get("DIPC_LIB")
    if env:
        return env
    root = Path(__file__).resolve().parent.parent.parent
    return str(root / "target" / "release" / "libdipc.so")


_libs = {}


def load(lib_path=None):
    """The library at lib_path (default: default_lib_path()), loaded once,
    with every function's argument and result types declared: ctypes would
    otherwise pass a double as an int and cut a uint64 handle to 32 bits."""
    path = lib_path or default_lib_path()
    lib = _libs.get(path)
    if lib is not None:
        return lib
    lib = ctypes.CDLL(path)
    h = ctypes.c_uint64
    dbl_p = ctypes.POINTER(ctypes.c_double)
    size_p = ctypes.POINTER(ctypes.c_size_t)
    sigs = {
        "dipc_create": ([ctypes.c_char_p, ctypes.POINTER(h)], ctypes.c_int),
        "dipc_readings": ([h, size_p], ctypes.c_int),
        "dipc_period": ([h, dbl_p], ctypes.c_int),
        "dipc_step": ([h, ctypes.c_double, dbl_p, ctypes.c_size_t, dbl_p], ctypes.c_int),
        "dipc_step_counts": ([h, ctypes.c_double, ctypes.POINTER(ctypes.c_int64), dbl_p],
                             ctypes.c_int),
        "dipc_mode": ([h, ctypes.c_char_p, ctypes.c_size_t, ctypes.c_char_p, ctypes.c_size_t],
                      ctypes.c_int),
        "dipc_reset": ([h], ctypes.c_int),
        "dipc_free": ([h], ctypes.c_int),
        "dipc_last_error": ([ctypes.c_char_p, ctypes.c_size_t], ctypes.c_size_t),
    }
    for name, (argtypes, restype) in sigs.items():
        fn = getattr(lib, name)
        fn.argtypes = argtypes
        fn.restype = restype
    _libs[path] = lib
    return lib


def last_error(lib):
    """This thread's last error, whole (asked again if the first buffer was
    too short: the call returns the full length)."""
    size = 512
    while True:
        buf = ctypes.create_string_buffer(size)
        full = lib.dipc_last_error(buf, size)
        if full < size:
            return buf.value.decode("utf-8", "replace")
        size = full + 1


class Controller:
    """One controller (dipc_create) for a scenario's JSON text: a `dipc
    simulate --json` output, an app export or a bare scenario object."""

    def __init__(self, scenario_json_text, lib_path=None):
        self._lib = load(lib_path)
        self._h = 0
        if isinstance(scenario_json_text, str):
            scenario_json_text = scenario_json_text.encode("utf-8")
        handle = ctypes.c_uint64(0)
        self._check(self._lib.dipc_create(scenario_json_text, ctypes.byref(handle)))
        self._h = handle.value
        count = ctypes.c_size_t(0)
        self._check(self._lib.dipc_readings(self._h, ctypes.byref(count)))
        period = ctypes.c_double(0.0)
        self._check(self._lib.dipc_period(self._h, ctypes.byref(period)))
        #: How many readings step() takes: 3 (x, th1, th2) or 6 (and the rates).
        self.readings = count.value
        #: The sample period the controller was designed for (s).
        self.period = period.value
        # Buffers made once, so that a step in the rig loop builds no ctypes
        # arrays.
        self._in = (ctypes.c_double * self.readings)()
        self._counts = (ctypes.c_int64 * 3)()
        self._out = (ctypes.c_double * 2)()
        self._mode = ctypes.create_string_buffer(64)
        self._reason = ctypes.create_string_buffer(1024)

    def _check(self, status):
        if status != OK:
            raise DipcError(status, last_error(self._lib))

    def step(self, t, readings):
        """One sample at time t (s): readings x, th1, th2 [, xdot, th1dot,
        th2dot]; returns the commands (u1 in N, u2 in N*m)."""
        if len(readings) == self.readings:
            buf = self._in
            for i, v in enumerate(readings):
                buf[i] = v
        else:  # the library refuses it, with its own message
            buf = (ctypes.c_double * max(len(readings), 1))(*readings)
        self._check(self._lib.dipc_step(self._h, t, buf, len(readings), self._out))
        return self._out[0], self._out[1]

    def step_counts(self, t, counts):
        """As step(), from encoder counts (cart, joint 1, joint 2)."""
        if len(counts) != 3:
            raise ValueError(f"step_counts takes 3 counts, not {len(counts)}")
        for i, c in enumerate(counts):
            self._counts[i] = c
        self._check(self._lib.dipc_step_counts(self._h, t, self._counts, self._out))
        return self._out[0], self._out[1]

    def mode(self):
        """(name, reason) of the current mode, e.g. ("lqr", "...")."""
        self._check(self._lib.dipc_mode(self._h, self._mode, len(self._mode),
                                        self._reason, len(self._reason)))
        return (self._mode.value.decode("utf-8", "replace"),
                self._reason.value.decode("utf-8", "replace"))

    def reset(self):
        """Back to the state just after creation (allocates: not in the loop)."""
        self._check(self._lib.dipc_reset(self._h))

    def close(self):
        """Frees the controller; calling it again does nothing."""
        h, self._h = self._h, 0
        if h:
            self._check(self._lib.dipc_free(h))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
