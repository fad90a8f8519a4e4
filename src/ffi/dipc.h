/*
 * dipc.h: the sampled controller of a dipc scenario, callable from C.
 *
 * The controller is the one `dipc simulate` runs for the same scenario: the
 * method, its hand watch, the velocity filter, the observer, the delay
 * predictor and the actuators' limits, fed with what the rig's sensors
 * read and nothing else. Built by `cargo rustc --release --lib
 * --no-default-features --crate-type cdylib --crate-type staticlib` into
 * target/release/libdipc.so and libdipc.a (docs/rig.md, "Run it on your
 * rig").
 *
 * Units are SI: seconds, metres, radians, newtons and newton-metres, in the
 * model's conventions (x the cart's position; th1 link 1's angle from the
 * horizontal, pi/2 upright; th2 link 2's angle relative to link 1).
 *
 * Every function returns a dipc_status; on anything but DIPC_OK nothing
 * was changed and dipc_last_error gives the reason. No function aborts or
 * unwinds into the caller. dipc_step and dipc_step_counts allocate nothing.
 */
#ifndef DIPC_H
#define DIPC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A controller: an index and a generation, so that a freed or stale handle
 * is refused (DIPC_BAD_HANDLE), never followed. 0 is never a handle. */
typedef uint64_t dipc_handle;

typedef enum dipc_status {
    DIPC_OK = 0,
    /* A null pointer, a wrong number of readings, a buffer of length 0. */
    DIPC_BAD_ARGUMENT = 1,
    /* The scenario is not JSON, not a scenario, cannot run, is not sampled
     * (no control_rate), or its method cannot run in real time. */
    DIPC_BAD_SCENARIO = 2,
    /* A reading or time that is not finite, or a time not after the last
     * sample's. */
    DIPC_BAD_READING = 3,
    /* Never created, already freed, or from a slot used again since. */
    DIPC_BAD_HANDLE = 4,
    /* The controller stopped on an internal error (a bug: please report
     * it with the scenario and the readings); free it. */
    DIPC_FAILED = 5
} dipc_status;

/* Builds the controller of a scenario: a `dipc simulate --json` output, an
 * app export or a bare scenario object, NUL-terminated UTF-8. */
int dipc_create(const char *scenario_json, dipc_handle *out);

/* How many readings dipc_step takes: 3 (x, th1, th2: encoders, the
 * velocities are the controller's own), or 6 (x, th1, th2, xdot, th1dot,
 * th2dot: the sensors read rates). */
int dipc_readings(dipc_handle h, size_t *count);

/* The sample period the controller was designed for (s). */
int dipc_period(dipc_handle h, double *seconds);

/* One control sample at time t (s): the readings in the order above; the
 * commands to send back in commands[0] (cart force, N) and commands[1]
 * (joint torque, N*m), within the actuators' limits. */
int dipc_step(dipc_handle h, double t, const double *readings, size_t count,
              double commands[2]);

/* As dipc_step, from encoder counts (cart, joint 1, joint 2), each axis
 * zero at the model's zero: a count is one cart encoder step (enc_cart
 * metres) or one joint encoder step (2*pi/enc_counts rad). Only for a
 * scenario with encoders on all three axes. */
int dipc_step_counts(dipc_handle h, double t, const int64_t counts[3],
                     double commands[2]);

/* The current mode's name (e.g. "pump+", "lqr", "held") and why it was
 * entered, NUL-terminated, cut to the buffers' lengths (at least 1). */
int dipc_mode(dipc_handle h, char *mode, size_t mode_len, char *reason,
              size_t reason_len);

/* Back to the state just after dipc_create (allocates: not inside a
 * real-time loop). */
int dipc_reset(dipc_handle h);

/* Frees the controller; the handle is refused from then on. */
int dipc_free(dipc_handle h);

/* The last error on this thread, NUL-terminated, cut to len (at least 1);
 * returns the message's full length in bytes. */
size_t dipc_last_error(char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* DIPC_H */
