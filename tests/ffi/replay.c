/*
 * replay: feeds a rig log back through the C ABI and checks that the
 * controller sends, bit for bit, the commands the log recorded.
 *
 *   replay SCENARIO.json RIGLOG.csv [--expect-mode NAME]
 *
 * SCENARIO.json is what `dipc simulate --json` wrote for the run and
 * RIGLOG.csv what its `--rig-log` wrote. The log holds exactly what the
 * controller saw (the sensors' readings) and what it answered (u1, u2), so
 * the ABI, fed the same readings at the same instants, must answer the same
 * doubles: any difference, even one ulp, means the C path is not the
 * controller `simulate` ran.
 *
 * Exit 0: every sample matched. Exit 1: a mismatch, a call that failed, or
 * the expected mode never seen. Exit 2: usage, a file that cannot be read,
 * a log that cannot be parsed.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dipc.h"
#include "files.h"

#define MAX_COLS 64
#define MAX_MODES 32
#define MODE_LEN 64


/* The last error's text; a fixed buffer is enough for a diagnostic. */
static const char *last_error(void)
{
    static char msg[1024];
    dipc_last_error(msg, sizeof msg);
    return msg;
}

/* Cuts the line starting at *cursor off the buffer (in place) and returns
 * it without its "\n" or "\r\n"; NULL at the end of the buffer. */
static char *next_line(char **cursor)
{
    char *line = *cursor, *end;
    if (*line == '\0')
        return NULL;
    end = strchr(line, '\n');
    if (end) {
        *end = '\0';
        *cursor = end + 1;
    } else {
        *cursor = line + strlen(line);
    }
    end = line + strlen(line);
    if (end > line && end[-1] == '\r')
        end[-1] = '\0';
    return line;
}

/* Splits a line on commas in place; returns the number of fields, or
 * MAX_COLS + 1 if there are more than we keep. */
static size_t split(char *line, char *fields[MAX_COLS])
{
    size_t n = 0;
    for (;;) {
        char *comma = strchr(line, ',');
        if (n == MAX_COLS)
            return MAX_COLS + 1;
        fields[n++] = line;
        if (!comma)
            return n;
        *comma = '\0';
        line = comma + 1;
    }
}

/* A log line the harness skips: blank, or a `#` comment (cli.md). */
static int skipped(const char *line)
{
    return line[0] == '\0' || line[0] == '#';
}

static uint64_t bits(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

int main(int argc, char **argv)
{
    /* The columns the replay needs, by header name; the rates only when
     * the controller takes 6 readings. */
    static const char *const names[] = {"t",  "x",    "th1",    "th2",   "u1",
                                        "u2", "xdot", "th1dot", "th2dot"};
    enum { T, X, TH1, TH2, U1, U2, XDOT, TH1DOT, TH2DOT, NAMES };
    int col[NAMES];
    const char *expect_mode = NULL;
    char *scenario, *log, *cursor, *line, *fields[MAX_COLS];
    char modes[MAX_MODES][MODE_LEN];
    size_t n_modes = 0, n_cols, n_readings, samples = 0, lineno = 0, i;
    dipc_handle h = 0;
    int status;

    if (argc == 5 && strcmp(argv[3], "--expect-mode") == 0) {
        expect_mode = argv[4];
    } else if (argc != 3) {
        fprintf(stderr, "usage: %s SCENARIO.json RIGLOG.csv [--expect-mode NAME]\n",
                argv[0]);
        return 2;
    }

    scenario = read_file(argv[1]);
    if (!scenario)
        return 2;
    status = dipc_create(scenario, &h);
    free(scenario); /* the controller keeps nothing of the text */
    if (status != DIPC_OK) {
        fprintf(stderr, "dipc_create(%s): status %d: %s\n", argv[1], status, last_error());
        return 1;
    }
    status = dipc_readings(h, &n_readings);
    if (status != DIPC_OK || (n_readings != 3 && n_readings != 6)) {
        fprintf(stderr, "dipc_readings: status %d, count %zu: %s\n", status, n_readings,
                last_error());
        return 1;
    }

    log = read_file(argv[2]);
    if (!log)
        return 2;
    cursor = log;

    /* The header: the first line that is not a comment. */
    do {
        line = next_line(&cursor);
        lineno++;
    } while (line && skipped(line));
    if (!line) {
        fprintf(stderr, "%s: no header\n", argv[2]);
        return 2;
    }
    n_cols = split(line, fields);
    if (n_cols > MAX_COLS) {
        fprintf(stderr, "%s: more than %d columns\n", argv[2], MAX_COLS);
        return 2;
    }
    for (i = 0; i < NAMES; i++) {
        size_t c;
        col[i] = -1;
        for (c = 0; c < n_cols; c++)
            if (strcmp(fields[c], names[i]) == 0)
                col[i] = (int)c;
        if (col[i] < 0 && (i < XDOT || n_readings == 6)) {
            fprintf(stderr, "%s: no column %s (the controller takes %zu readings)\n",
                    argv[2], names[i], n_readings);
            return 2;
        }
    }

    while ((line = next_line(&cursor)) != NULL) {
        double v[NAMES] = {0}, readings[6], commands[2];
        char mode[MODE_LEN], reason[8];
        lineno++;
        if (skipped(line))
            continue;
        if (split(line, fields) != n_cols) {
            fprintf(stderr, "%s:%zu: not %zu fields\n", argv[2], lineno, n_cols);
            return 2;
        }
        /* strtod is correctly rounded (glibc), and the log's numbers are
         * in shortest round-trip form: this gives back the very doubles
         * the simulation wrote. */
        for (i = 0; i < NAMES; i++) {
            char *end;
            if (col[i] < 0)
                continue;
            v[i] = strtod(fields[col[i]], &end);
            if (end == fields[col[i]] || *end != '\0') {
                fprintf(stderr, "%s:%zu: column %s: not a number: \"%s\"\n", argv[2], lineno,
                        names[i], fields[col[i]]);
                return 2;
            }
        }
        /* The ABI's order: x, th1, th2, then (6 readings) the rates. */
        readings[0] = v[X];
        readings[1] = v[TH1];
        readings[2] = v[TH2];
        readings[3] = v[XDOT];
        readings[4] = v[TH1DOT];
        readings[5] = v[TH2DOT];

        samples++;
        status = dipc_step(h, v[T], readings, n_readings, commands);
        if (status != DIPC_OK) {
            fprintf(stderr, "row %zu (line %zu), t=%.17g: dipc_step: status %d: %s\n", samples,
                    lineno, v[T], status, last_error());
            return 1;
        }
        /* Bit patterns, not ==: -0.0 against 0.0, or a NaN, is a mismatch
         * too. */
        for (i = 0; i < 2; i++) {
            double want = v[U1 + i];
            if (bits(commands[i]) != bits(want)) {
                fprintf(stderr,
                        "row %zu (line %zu), t=%.17g: u%zu mismatch: expected %.17g "
                        "(0x%016llx), got %.17g (0x%016llx)\n",
                        samples, lineno, v[T], i + 1, want, (unsigned long long)bits(want),
                        commands[i], (unsigned long long)bits(commands[i]));
                return 1;
            }
        }

        /* The mode after this sample; the reason is not needed here, so a
         * short buffer (the ABI cuts it). */
        status = dipc_mode(h, mode, sizeof mode, reason, sizeof reason);
        if (status != DIPC_OK) {
            fprintf(stderr, "row %zu: dipc_mode: status %d: %s\n", samples, status,
                    last_error());
            return 1;
        }
        for (i = 0; i < n_modes && strcmp(modes[i], mode) != 0; i++)
            ;
        if (i == n_modes && n_modes < MAX_MODES)
            memcpy(modes[n_modes++], mode, sizeof mode);
    }
    free(log);

    if (samples == 0) {
        fprintf(stderr, "%s: no rows\n", argv[2]);
        return 2;
    }
    status = dipc_free(h);
    if (status != DIPC_OK) {
        fprintf(stderr, "dipc_free: status %d: %s\n", status, last_error());
        return 1;
    }

    printf("replay: %zu samples, 0 mismatches, modes: ", samples);
    for (i = 0; i < n_modes; i++)
        printf("%s%s", i ? "," : "", modes[i]);
    printf("\n");

    if (expect_mode) {
        for (i = 0; i < n_modes && strcmp(modes[i], expect_mode) != 0; i++)
            ;
        if (i == n_modes) {
            fprintf(stderr, "replay: mode %s never seen\n", expect_mode);
            return 1;
        }
    }
    return 0;
}
