/*
 * errors: the C ABI's error paths, one check at a time.
 *
 *   errors SCENARIO.json
 *
 * SCENARIO.json is any sampled scenario (run.sh gives the rig's). Each
 * check prints `ok: <what>`; the first that fails prints why and exits 1.
 * The header's promises checked here: every refusal has its own status and
 * a message, a refused call changes nothing, a freed or stale handle is
 * refused rather than followed, and dipc_last_error cuts but reports the
 * full length.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dipc.h"
#include "files.h"

/* Upright link 1: a plausible reading (M_PI_2 is not C11). */
#define HALF_PI 1.5707963267948966

static int passed;

static const char *status_name(int s)
{
    switch (s) {
    case DIPC_OK: return "DIPC_OK";
    case DIPC_BAD_ARGUMENT: return "DIPC_BAD_ARGUMENT";
    case DIPC_BAD_SCENARIO: return "DIPC_BAD_SCENARIO";
    case DIPC_BAD_READING: return "DIPC_BAD_READING";
    case DIPC_BAD_HANDLE: return "DIPC_BAD_HANDLE";
    case DIPC_FAILED: return "DIPC_FAILED";
    default: return "(not a dipc_status)";
    }
}

/* The last error's text, in a buffer big enough for any diagnostic. */
static const char *last_error(void)
{
    static char msg[4096];
    dipc_last_error(msg, sizeof msg);
    return msg;
}

static void fail(const char *what, int got, int want)
{
    fprintf(stderr, "FAIL: %s: status %s (%d), expected %s; last error: \"%s\"\n", what,
            status_name(got), got, status_name(want), last_error());
    exit(1);
}

/* A call that must give `want` (and, if not OK, leave a message). */
static void expect(const char *what, int got, int want)
{
    if (got != want)
        fail(what, got, want);
    if (want != DIPC_OK && last_error()[0] == '\0') {
        fprintf(stderr, "FAIL: %s: %s but no message\n", what, status_name(got));
        exit(1);
    }
    printf("ok: %s\n", what);
    passed++;
}


static dipc_handle create(const char *scenario)
{
    dipc_handle h = 0;
    int s = dipc_create(scenario, &h);
    if (s != DIPC_OK)
        fail("dipc_create(SCENARIO.json)", s, DIPC_OK);
    if (h == 0) {
        fprintf(stderr, "FAIL: dipc_create gave handle 0, which is never a handle\n");
        exit(1);
    }
    return h;
}

int main(int argc, char **argv)
{
    double readings[7] = {0.0, 0.0, HALF_PI, 0.0, 0.0, 0.0, 0.0};
    double u[2];
    char *scenario;
    dipc_handle h, old, fresh;
    size_t n;
    int s;

    if (argc != 2) {
        fprintf(stderr, "usage: %s SCENARIO.json\n", argv[0]);
        return 2;
    }
    scenario = read_file(argv[1]);

    /* (e) first: no controller exists yet, so no handle can be valid. */
    expect("dipc_step on handle 0 -> DIPC_BAD_HANDLE",
           dipc_step(0, 0.0, readings, 3, u), DIPC_BAD_HANDLE);
    expect("dipc_step on made-up handle 12345 before any create -> DIPC_BAD_HANDLE",
           dipc_step(12345, 0.0, readings, 3, u), DIPC_BAD_HANDLE);

    /* (a) */
    h = 0;
    expect("dipc_create(\"not json\") -> DIPC_BAD_SCENARIO with a message",
           dipc_create("not json", &h), DIPC_BAD_SCENARIO);

    /* (b) "{}" is JSON but no sampled scenario: which refusal it is depends
     * on how the defaults are read, so only "refused, with a message". */
    s = dipc_create("{}", &h);
    if (s == DIPC_OK) {
        fprintf(stderr, "FAIL: dipc_create(\"{}\") accepted\n");
        return 1;
    }
    expect("dipc_create(\"{}\") refused with a message", s, s);
    printf("    (%s: %s)\n", status_name(s), last_error());

    /* (c) */
    expect("dipc_create(NULL, &h) -> DIPC_BAD_ARGUMENT", dipc_create(NULL, &h),
           DIPC_BAD_ARGUMENT);
    expect("dipc_create(scenario, NULL) -> DIPC_BAD_ARGUMENT", dipc_create(scenario, NULL),
           DIPC_BAD_ARGUMENT);

    h = create(scenario);
    expect("dipc_readings", dipc_readings(h, &n), DIPC_OK);
    if (n != 3 && n != 6) {
        fprintf(stderr, "FAIL: dipc_readings gave %zu, neither 3 nor 6\n", n);
        return 1;
    }

    /* (d) A NaN in th1: refused, the message names it, and nothing
     * changed, so the same instant is still open for a good sample. */
    readings[1] = nan("");
    expect("dipc_step with a NaN th1 -> DIPC_BAD_READING", dipc_step(h, 0.0, readings, n, u),
           DIPC_BAD_READING);
    if (!strstr(last_error(), "th1") && !strstr(last_error(), "reading")) {
        fprintf(stderr, "FAIL: the NaN's message names neither th1 nor a reading: \"%s\"\n",
                last_error());
        return 1;
    }
    printf("ok: the message names the reading (\"%s\")\n", last_error());
    passed++;
    readings[1] = HALF_PI;
    expect("after the refused NaN, t=0 still steps", dipc_step(h, 0.0, readings, n, u),
           DIPC_OK);

    /* (h) The same t again, then a NaN t. */
    expect("dipc_step at the same t twice -> DIPC_BAD_READING",
           dipc_step(h, 0.0, readings, n, u), DIPC_BAD_READING);
    expect("dipc_step at t = NaN -> DIPC_BAD_READING", dipc_step(h, nan(""), readings, n, u),
           DIPC_BAD_READING);

    /* (g) Too many and too few readings, and no readings at all. */
    expect("dipc_step with count = dipc_readings + 1 -> DIPC_BAD_ARGUMENT",
           dipc_step(h, 0.001, readings, n + 1, u), DIPC_BAD_ARGUMENT);
    expect("dipc_step with count = dipc_readings - 1 -> DIPC_BAD_ARGUMENT",
           dipc_step(h, 0.001, readings, n - 1, u), DIPC_BAD_ARGUMENT);
    expect("dipc_step with readings NULL -> DIPC_BAD_ARGUMENT",
           dipc_step(h, 0.001, NULL, n, u), DIPC_BAD_ARGUMENT);
    expect("dipc_step with commands NULL -> DIPC_BAD_ARGUMENT",
           dipc_step(h, 0.001, readings, n, NULL), DIPC_BAD_ARGUMENT);
    expect("after the refusals, t=0.001 still steps", dipc_step(h, 0.001, readings, n, u),
           DIPC_OK);

    /* Buffers of length 0 are refused (the header: "at least 1"). */
    {
        char mode[2], reason[2];
        expect("dipc_mode with a 0-length buffer -> DIPC_BAD_ARGUMENT",
               dipc_mode(h, mode, 0, reason, sizeof reason), DIPC_BAD_ARGUMENT);
        memset(mode, 'X', sizeof mode);
        expect("dipc_mode with 2-byte buffers", dipc_mode(h, mode, sizeof mode, reason,
                                                          sizeof reason), DIPC_OK);
        if (mode[1] != '\0' || strlen(mode) > 1) {
            fprintf(stderr, "FAIL: dipc_mode did not cut the name to the buffer\n");
            return 1;
        }
        printf("ok: dipc_mode cuts to the buffer\n");
        passed++;
    }

    /* (f) A freed handle is refused, by step and by a second free; a new
     * controller (which may take the same slot) does not revive it. */
    old = h;
    expect("dipc_free", dipc_free(old), DIPC_OK);
    expect("dipc_step after dipc_free -> DIPC_BAD_HANDLE",
           dipc_step(old, 0.002, readings, n, u), DIPC_BAD_HANDLE);
    expect("dipc_free twice -> DIPC_BAD_HANDLE", dipc_free(old), DIPC_BAD_HANDLE);
    fresh = create(scenario);
    if (fresh == old) {
        fprintf(stderr, "FAIL: the new controller got the freed handle back\n");
        return 1;
    }
    expect("the freed handle stays refused after a new create",
           dipc_step(old, 0.0, readings, n, u), DIPC_BAD_HANDLE);
    expect("dipc_reset on the freed handle -> DIPC_BAD_HANDLE", dipc_reset(old),
           DIPC_BAD_HANDLE);
    expect("the new handle steps", dipc_step(fresh, 0.0, readings, n, u), DIPC_OK);

    /* (i) A 1-byte buffer gets only the NUL; the return is the whole
     * message's length. Provoke a known error first. */
    {
        char one[2] = {'X', 'Y'};
        size_t full, cut;
        s = dipc_step(fresh, 0.0, readings, n, u); /* same t: refused */
        if (s != DIPC_BAD_READING)
            fail("dipc_step at the same t (to set the last error)", s, DIPC_BAD_READING);
        full = strlen(last_error());
        cut = dipc_last_error(one, 1);
        if (one[0] != '\0' || one[1] != 'Y' || cut != full || full == 0) {
            fprintf(stderr,
                    "FAIL: dipc_last_error(buf, 1): buf[0]=0x%02x buf[1]=0x%02x, "
                    "returned %zu, message length %zu\n",
                    (unsigned char)one[0], (unsigned char)one[1], cut, full);
            return 1;
        }
        printf("ok: dipc_last_error with a 1-byte buffer writes just a NUL, returns %zu\n",
               cut);
        passed++;
    }

    expect("dipc_free (the new handle)", dipc_free(fresh), DIPC_OK);
    free(scenario);
    printf("errors: %d checks passed\n", passed);
    return 0;
}
