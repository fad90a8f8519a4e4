/*
 * ffi_step: how long one dipc_step takes, against the sample period's
 * budget.
 *
 *   ffi_step SCENARIO.json RIGLOG.csv [N=100000]
 *
 * Replays the rig log's readings (as tests/ffi/replay.c does) for N steps,
 * timing each call on its own with CLOCK_MONOTONIC: a rig cares about the
 * worst sample, not the mean, so the line gives the median, p99.9 and max.
 * When the log runs out, dipc_reset (untimed: it allocates, and a rig does
 * not call it in its loop) and start again from row 0, so every timed call
 * is a sample of a real run, swing-up, catch and balance alike.
 *
 * On a shared or virtual machine the maximum is mostly the machine's: a
 * preemption or a host's interrupt lands inside some call. Two more
 * figures separate the controller's own worst case from it: the slowest
 * sample at its best over the laps of the log (the work one sample takes),
 * and the same clock around a fixed stretch of arithmetic as long as the
 * median step, timed as often (the machine's own p99.9 and maximum).
 *
 * Build: cc -O2 -std=c11 -Wall -Wextra -Werror -pedantic -Isrc/ffi
 *        benches/ffi_step.c -Ltarget/release -ldipc -lm -o target/ffi/ffi_step
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, uname */

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>

#include "dipc.h"
#include "../tests/ffi/files.h"


static void die(const char *what, int status)
{
    char msg[1024];
    dipc_last_error(msg, sizeof msg);
    fprintf(stderr, "%s: status %d: %s\n", what, status, msg);
    exit(1);
}

/* The log's rows as t followed by n readings, located by header name
 * (the same columns replay.c reads); `#` and blank lines skipped. */
static double *load_log(const char *path, size_t n, size_t *rows)
{
    static const char *const names[] = {"t", "x", "th1", "th2", "xdot", "th1dot", "th2dot"};
    int col[7];
    size_t stride = n + 1, cap = 1024, count = 0, i;
    char *text = read_file(path), *line = text, *next;
    double *out = malloc(cap * stride * sizeof *out);
    int header = 1;

    if (!out) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
    for (; *line; line = next) {
        char *end = strchr(line, '\n');
        next = end ? end + 1 : line + strlen(line);
        if (end)
            *end = '\0';
        if (end && end > line && end[-1] == '\r')
            end[-1] = '\0';
        if (line[0] == '\0' || line[0] == '#')
            continue;
        if (header) {
            /* Field index of each wanted column. */
            for (i = 0; i < stride; i++) {
                const char *p = line;
                int c = 0;
                size_t len = strlen(names[i]);
                col[i] = -1;
                for (;;) {
                    if (strncmp(p, names[i], len) == 0 && (p[len] == ',' || p[len] == '\0'))
                        col[i] = c;
                    p = strchr(p, ',');
                    if (!p)
                        break;
                    p++;
                    c++;
                }
                if (col[i] < 0) {
                    fprintf(stderr, "%s: no column %s\n", path, names[i]);
                    exit(2);
                }
            }
            header = 0;
            continue;
        }
        if (count == cap) {
            double *bigger;
            cap *= 2;
            bigger = realloc(out, cap * stride * sizeof *out);
            if (!bigger) {
                fprintf(stderr, "out of memory\n");
                exit(2);
            }
            out = bigger;
        }
        for (i = 0; i < stride; i++) {
            const char *p = line;
            int c;
            for (c = 0; c < col[i] && p; c++) {
                p = strchr(p, ',');
                if (p)
                    p++;
            }
            if (!p) {
                fprintf(stderr, "%s: row %zu: too few fields\n", path, count + 1);
                exit(2);
            }
            out[count * stride + i] = strtod(p, NULL);
        }
        count++;
    }
    free(text);
    if (count == 0) {
        fprintf(stderr, "%s: no rows\n", path);
        exit(2);
    }
    *rows = count;
    return out;
}

/* A fixed stretch of arithmetic: `k` dependent multiply-adds. */
static double busy(long k)
{
    volatile double x = 1.0;
    long i;
    for (i = 0; i < k; i++)
        x = x * 0.999999 + 1e-6;
    return x;
}

/* Times `steps` runs of busy(k) as the steps were timed (sorted, in us). */
static void floor_of(long k, size_t steps, double *us);

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* "model name" from /proc/cpuinfo, else the machine from uname. */
static void cpu_model(char *buf, size_t len)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[512];
    struct utsname u;
    if (f) {
        while (fgets(line, sizeof line, f)) {
            char *colon = strchr(line, ':');
            if (strncmp(line, "model name", 10) == 0 && colon) {
                colon += 1 + (colon[1] == ' ');
                colon[strcspn(colon, "\n")] = '\0';
                snprintf(buf, len, "%s", colon);
                fclose(f);
                return;
            }
        }
        fclose(f);
    }
    snprintf(buf, len, "%s", uname(&u) == 0 ? u.machine : "unknown cpu");
}

static double seconds(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

static void floor_of(long k, size_t steps, double *us)
{
    size_t i;
    for (i = 0; i < steps; i++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        busy(k);
        clock_gettime(CLOCK_MONOTONIC, &b);
        us[i] = seconds(&a, &b) * 1e6;
    }
    qsort(us, steps, sizeof *us, by_value);
}

/* p99.9: the smallest time at least 99.9 % of the calls kept to. */
static double p999(const double *sorted, size_t n)
{
    return sorted[(n * 999 + 999) / 1000 - 1];
}

int main(int argc, char **argv)
{
    char *scenario, cpu[256];
    const char *name;
    dipc_handle h;
    size_t n, rows, row = 0, steps = 100000, i, stride;
    double *log, *us, *best, period, u[2], worst = 0.0, median;
    long k = 1000;
    int s;

    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: %s SCENARIO.json RIGLOG.csv [N=100000]\n", argv[0]);
        return 2;
    }
    if (argc == 4) {
        char *end;
        steps = strtoul(argv[3], &end, 10);
        if (*end != '\0' || steps == 0) {
            fprintf(stderr, "N: not a positive count: %s\n", argv[3]);
            return 2;
        }
    }
    scenario = read_file(argv[1]);
    if ((s = dipc_create(scenario, &h)) != DIPC_OK)
        die("dipc_create", s);
    free(scenario);
    if ((s = dipc_readings(h, &n)) != DIPC_OK)
        die("dipc_readings", s);
    if ((s = dipc_period(h, &period)) != DIPC_OK)
        die("dipc_period", s);
    log = load_log(argv[2], n, &rows);
    stride = n + 1;
    us = malloc(steps * sizeof *us);
    best = malloc(rows * sizeof *best);
    if (!us || !best) {
        fprintf(stderr, "out of memory\n");
        return 2;
    }

    for (i = 0; i < rows; i++)
        best[i] = 1e30;
    for (i = 0; i < rows; i++)
        best[i] = 1e30;
    for (i = 0; i < steps; i++) {
        struct timespec a, b;
        const double *r;
        if (row == rows) {
            if ((s = dipc_reset(h)) != DIPC_OK)
                die("dipc_reset", s);
            row = 0;
        }
        r = log + row++ * stride;
        clock_gettime(CLOCK_MONOTONIC, &a);
        s = dipc_step(h, r[0], r + 1, n, u);
        clock_gettime(CLOCK_MONOTONIC, &b);
        if (s != DIPC_OK)
            die("dipc_step", s);
        us[i] = seconds(&a, &b) * 1e6;
        if (us[i] < best[row - 1])
            best[row - 1] = us[i];
    }
    dipc_free(h);
    for (i = 0; i < rows && steps >= rows; i++)
        if (best[i] > worst)
            worst = best[i];

    qsort(us, steps, sizeof *us, by_value);
    median = us[(steps - 1) / 2];
    cpu_model(cpu, sizeof cpu);
    name = strrchr(argv[1], '/');
    name = name ? name + 1 : argv[1];
    printf("ffi_step: %zu steps of %s, median %.1f us, p99.9 %.1f us, max %.1f us "
           "(%g ms budget at %g kHz) on %s\n",
           steps, name, median, p999(us, steps), us[steps - 1], period * 1e3, 1e-3 / period,
           cpu);
    if (steps >= rows)
        printf("ffi_step: the slowest of its %zu samples at its best of %zu laps: %.1f us\n",
               rows, steps / rows, worst);
    /* Lengthen the arithmetic until it takes the median step's time. */
    for (;;) {
        floor_of(k, 201, us);
        if (us[100] >= median)
            break;
        k *= 2;
    }
    floor_of(k, steps, us);
    printf("ffi_step: the machine: %.1f us of fixed arithmetic timed %zu times, p99.9 %.1f us, "
           "max %.1f us\n",
           us[(steps - 1) / 2], steps, p999(us, steps), us[steps - 1]);
    free(best);
    free(us);
    free(log);
    return 0;
}
