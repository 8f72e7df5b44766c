/* Whole-file reading and writing for the tests that run the kit's programs (test_cli,
 * test_paper, test_scene_errors, test_ensemble), and a text edited. Failures are test failures. */
#ifndef SOK3_TESTS_FILES_H
#define SOK3_TESTS_FILES_H

#include <criterion/criterion.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    cr_assert_not_null(f, "fopen(%s): %s", path, strerror(errno));
    size_t len = strlen(text);
    cr_assert_eq(fwrite(text, 1, len, f), len);
    cr_assert_eq(fclose(f), 0);
}

/* The file's bytes, NUL-terminated, their count in *n (unless NULL); the caller frees. */
static inline char *read_bytes(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    cr_assert_not_null(f, "fopen(%s): %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    cr_assert_not_null(buf);
    for (;;) {
        if (len + 1 == cap) {
            cap *= 2;
            buf = realloc(buf, cap);
            cr_assert_not_null(buf);
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, f);
        if (got == 0) break;
        len += got;
    }
    buf[len] = '\0';
    fclose(f);
    if (n) *n = len;
    return buf;
}

static inline char *read_text(const char *path) { return read_bytes(path, NULL); }

/* src with every occurrence of `from` replaced by `to` (which must occur). */
static inline char *replace(const char *src, const char *from, const char *to)
{
    cr_assert_not_null(strstr(src, from), "\"%s\" not in the text", from);
    size_t cap = strlen(src) * 2 + strlen(to) * 8 + 1, len = 0;
    char *out = malloc(cap);
    cr_assert_not_null(out);
    for (const char *p = src; *p;) {
        const char *hit = strstr(p, from);
        size_t keep = hit ? (size_t)(hit - p) : strlen(p);
        cr_assert_lt(len + keep + strlen(to) + 1, cap);
        memcpy(out + len, p, keep);
        len += keep;
        p += keep;
        if (hit) {
            memcpy(out + len, to, strlen(to));
            len += strlen(to);
            p += strlen(from);
        }
    }
    out[len] = '\0';
    return out;
}

#endif /* SOK3_TESTS_FILES_H */
