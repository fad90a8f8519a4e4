/*
 * loop.c: a minimal 1 kHz rig loop around libdipc (docs/rig.md, "Run it on
 * your rig"). Replace read_encoders() and send_commands() with the bench's
 * drivers; everything else is as a bench would run it.
 *
 *   loop SCENARIO.json [SECONDS]
 *
 * Build: cc -O2 -std=c11 -Wall -Wextra -Werror -pedantic -Isrc/ffi
 *        tests/ffi/loop.c target/release/libdipc.a -lm -lpthread -ldl -o loop
 *
 * As it stands the drivers read a pendulum at rest upright and send
 * nowhere, so CI runs it for a fraction of a second to show it links,
 * paces and stops cleanly.
 */
#define _POSIX_C_SOURCE 200809L /* clock_nanosleep */

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "dipc.h"

/* The bench's encoders: counts of the cart, joint 1 and joint 2, each zero
 * at the model's zero (cart centred, link 1 horizontal, link 2 in line
 * with link 1). A stand-in: at rest upright on a 4096-count encoder. */
static void read_encoders(int64_t counts[3])
{
    counts[0] = 0;
    counts[1] = 1024; /* a quarter turn: link 1 up */
    counts[2] = 0;
}

/* The bench's amplifiers: cart force (N) and joint torque (N*m). */
static void send_commands(const double u[2])
{
    (void)u;
}

static void fail(const char *what, int status)
{
    char msg[512];
    dipc_last_error(msg, sizeof msg);
    fprintf(stderr, "%s: status %d: %s\n", what, status, msg);
    exit(1);
}

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    long len;
    char *buf;
    if (!f || fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        perror(path);
        exit(2);
    }
    buf = malloc((size_t)len + 1);
    if (!buf || fread(buf, 1, (size_t)len, f) != (size_t)len) {
        perror(path);
        exit(2);
    }
    fclose(f);
    buf[len] = '\0';
    return buf;
}

int main(int argc, char **argv)
{
    dipc_handle h;
    double period, seconds = argc > 2 ? atof(argv[2]) : 10.0, u[2] = {0.0, 0.0};
    char mode[32], reason[256], *scenario;
    struct timespec next;
    long k, samples;
    int s;

    if (argc < 2) {
        fprintf(stderr, "usage: %s SCENARIO.json [SECONDS]\n", argv[0]);
        return 2;
    }
    /* Everything that allocates happens before the loop. */
    scenario = read_file(argv[1]);
    if ((s = dipc_create(scenario, &h)) != DIPC_OK)
        fail("dipc_create", s);
    free(scenario);
    if ((s = dipc_period(h, &period)) != DIPC_OK)
        fail("dipc_period", s);
    samples = (long)ceil(seconds / period);

    clock_gettime(CLOCK_MONOTONIC, &next);
    for (k = 0; k < samples; k++) {
        int64_t counts[3];
        /* The sample's time on the loop's own clock: k periods, as the
         * controller was designed for. */
        double t = (double)k * period;
        read_encoders(counts);
        if ((s = dipc_step_counts(h, t, counts, u)) != DIPC_OK) {
            /* A refused reading: stop the actuators, report, end. */
            const double zero[2] = {0.0, 0.0};
            send_commands(zero);
            fail("dipc_step_counts", s);
        }
        send_commands(u);
        /* Sleep to the next sample's instant (absolute: no drift). */
        next.tv_nsec += (long)(period * 1e9);
        while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            next.tv_sec++;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    }
    dipc_mode(h, mode, sizeof mode, reason, sizeof reason);
    printf("loop: %ld samples at %g Hz, mode %s (%s), last commands %g N, %g N*m\n", samples,
           1.0 / period, mode, reason, u[0], u[1]);
    dipc_free(h);
    return 0;
}
