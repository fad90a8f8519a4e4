/*
 * files.h: the harnesses' one helper beside the library: a whole file read
 * into a NUL-terminated string (dipc_create takes a C string). The example
 * loop (loop.c) keeps its own copy, to stand alone when copied.
 */
#ifndef DIPC_TESTS_FILES_H
#define DIPC_TESTS_FILES_H

#include <stdio.h>
#include <stdlib.h>

/* The file at `path`, NUL-terminated; exits with 2 if it cannot be read. */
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

#endif /* DIPC_TESTS_FILES_H */
