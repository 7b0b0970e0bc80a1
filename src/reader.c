/*
 * reader.c - what every reader shares (reader.h): the one number syntax
 * (also the switch parser's), lines and fields, and the reader frame with
 * its "<name>:<line>:" messages.
 */
/* newlocale/uselocale: POSIX.1-2008 (the Makefile sets it too) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include "reader.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"

#define IO_CHUNK 65536

/* --- numbers ----------------------------------------------------------- */

static int io_digit(char c) { return c >= '0' && c <= '9'; }

size_t io_number_length(const char *s)
{
    const char *p = s;
    size_t whole = 0, frac = 0;

    if (*p == '+' || *p == '-')
        p++;
    while (io_digit(p[whole]))
        whole++;
    p += whole;
    if (*p == '.') {
        p++;
        while (io_digit(p[frac]))
            frac++;
        p += frac;
    }
    if (whole == 0 && frac == 0)
        return 0;
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        if (*q == '+' || *q == '-')
            q++;
        if (io_digit(*q)) {
            while (io_digit(*q))
                q++;
            p = q;
        }
    }
    return (size_t)(p - s);
}

enum gdr_status io_locale_enter(struct io_locale *l)
{
    l->c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (l->c == (locale_t)0) {
        l->saved = (locale_t)0;
        return GDR_ERR_NOMEM;
    }
    l->saved = uselocale(l->c);
    return GDR_OK;
}

void io_locale_leave(struct io_locale *l)
{
    if (l->c == (locale_t)0)
        return;
    uselocale(l->saved);
    freelocale(l->c);
    l->c = (locale_t)0;
}

int io_parse_real(const char *s, double *value)
{
    size_t len = io_number_length(s);
    char *end;
    double x;

    if (len == 0 || s[len] != '\0')
        return IO_NOT_NUMBER;
    errno = 0;
    x = strtod(s, &end);
    if (end != s + len)
        return IO_NOT_NUMBER; /* cannot happen in the C locale */
    if (isinf(x))
        return IO_RANGE;
    if (x == 0) {
        /* "1e-999" underflows to 0: that is not the number written, so it is
         * out of range like 1e999 (a tiny subnormal result is kept). */
        for (const char *c = s; *c && *c != 'e' && *c != 'E'; c++)
            if (*c >= '1' && *c <= '9')
                return IO_RANGE;
    }
    *value = x;
    return 0;
}

int io_parse_long(const char *s, long lo, long hi, long *value)
{
    const char *p = s;
    int negative = 0;
    unsigned long long v = 0;

    if (*p == '+' || *p == '-')
        negative = *p++ == '-';
    if (!io_digit(*p))
        return IO_NOT_NUMBER;
    for (; io_digit(*p); p++) {
        if (v < 1000000000000000000ULL)
            v = v * 10 + (unsigned)(*p - '0');
        else
            v = ~0ULL; /* saturate: certainly out of range */
    }
    if (*p != '\0')
        return IO_NOT_NUMBER;
    if (v > (unsigned long long)LONG_MAX)
        return IO_RANGE;
    {
        long x = negative ? -(long)v : (long)v;
        if (x < lo || x > hi)
            return IO_RANGE;
        *value = x;
    }
    return 0;
}

/* --- lines and fields -------------------------------------------------- */

enum gdr_status io_lines_init(struct io_lines *r, FILE *stream, const char *name,
                              struct gdr_error *err)
{
    memset(r, 0, sizeof *r);
    r->stream = stream;
    r->name = name;
    r->chunk = gdr_malloc(IO_CHUNK);
    r->line_cap = 256;
    r->line = gdr_malloc(r->line_cap);
    if (r->chunk == NULL || r->line == NULL) {
        io_lines_free(r);
        return io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", name);
    }
    return GDR_OK;
}

void io_lines_free(struct io_lines *r)
{
    gdr_free(r->chunk);
    gdr_free(r->line);
    r->chunk = r->line = NULL;
}

static int io_lines_cr_only(struct io_lines *r, struct gdr_error *err)
{
    io_fail(err, GDR_ERR_INPUT,
            "%s:%ld: carriage returns (CR) inside the line: the file seems to have "
            "CR-only (old Mac) line ends; convert them to LF or CRLF", r->name, r->lineno);
    return -1;
}

/* A complete line: refuse a byte-order mark at the start of the file and a
 * carriage return with more text after it (CR-only line ends); trailing
 * CRs are CRLF line ends, which io_fields reads as spaces. */
static int io_lines_done(struct io_lines *r, struct gdr_error *err)
{
    size_t len = r->line_len;

    if (r->lineno == 1 && len >= 3 && memcmp(r->line, "\xEF\xBB\xBF", 3) == 0) {
        io_fail(err, GDR_ERR_INPUT,
                "%s:1: the file starts with a UTF-8 byte-order mark; save it as plain "
                "ASCII/UTF-8 without BOM", r->name);
        return -1;
    }
    while (len > 0 && r->line[len - 1] == '\r')
        len--;
    if (memchr(r->line, '\r', len) != NULL)
        return io_lines_cr_only(r, err);
    return 1;
}

/* Append n bytes to the current line, refusing NUL bytes and overlong lines. */
static int io_lines_append(struct io_lines *r, const char *bytes, size_t n,
                           struct gdr_error *err)
{
    if (memchr(bytes, '\0', n) != NULL) {
        io_fail(err, GDR_ERR_INPUT, "%s:%ld: NUL byte in the line (is this a text file?)",
                r->name, r->lineno);
        return -1;
    }
    if (r->line_len + n > IO_MAX_LINE) {
        if (memchr(r->line, '\r', r->line_len) != NULL || memchr(bytes, '\r', n) != NULL)
            return io_lines_cr_only(r, err);
        io_fail(err, GDR_ERR_INPUT,
                "%s:%ld: line longer than %d bytes (the limit of gdr's readers for one "
                "line; is this the right file?)", r->name, r->lineno, IO_MAX_LINE);
        return -1;
    }
    if (r->line_len + n + 1 > r->line_cap) {
        size_t cap = r->line_cap;
        char *grown;
        while (cap < r->line_len + n + 1)
            cap *= 2;
        grown = gdr_realloc(r->line, cap);
        if (grown == NULL) {
            io_fail(err, GDR_ERR_NOMEM, "out of memory reading %s", r->name);
            return -1;
        }
        r->line = grown;
        r->line_cap = cap;
    }
    memcpy(r->line + r->line_len, bytes, n);
    r->line_len += n;
    r->line[r->line_len] = '\0';
    return 0;
}

int io_lines_next(struct io_lines *r, struct gdr_error *err)
{
    int started = 0;

    r->line_len = 0;
    r->line[0] = '\0';
    for (;;) {
        if (r->chunk_pos == r->chunk_len) {
            if (r->at_eof)
                return started ? io_lines_done(r, err) : 0;
            r->chunk_len = fread(r->chunk, 1, IO_CHUNK, r->stream);
            r->chunk_pos = 0;
            if (r->chunk_len < IO_CHUNK) {
                if (ferror(r->stream)) {
                    char why[256];
                    int e = errno;
                    io_fail(err, GDR_ERR_IO, "cannot read %s: %s", r->name,
                            io_strerror(e ? e : EIO, why, sizeof why));
                    return -1;
                }
                r->at_eof = 1;
            }
            continue;
        }
        if (!started) {
            started = 1;
            r->lineno++;
        }
        {
            const char *start = r->chunk + r->chunk_pos;
            size_t avail = r->chunk_len - r->chunk_pos;
            const char *nl = memchr(start, '\n', avail);
            size_t n = nl ? (size_t)(nl - start) : avail;
            if (io_lines_append(r, start, n, err) != 0)
                return -1;
            r->chunk_pos += n + (nl ? 1 : 0);
            if (nl)
                return io_lines_done(r, err);
        }
    }
}

static int io_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

int io_fields(char *line, char **fields, int max)
{
    int n = 0;
    char *p = line;

    for (;;) {
        char *start;
        while (io_space(*p))
            p++;
        if (*p == '\0' || *p == '#')
            return n;
        start = p;
        while (*p != '\0' && *p != '#' && !io_space(*p))
            p++;
        if (p - start > IO_MAX_TOKEN)
            return -1;
        if (n < max)
            fields[n] = start;
        n++;
        if (*p == '#') {
            *p = '\0';
            return n;
        }
        if (*p != '\0')
            *p++ = '\0';
    }
}

/* --- the reader frame shared by every format ---------------------------- */


static enum gdr_status io_reader_vfail(struct io_reader *r, const char *fmt, va_list ap)
{
    char what[900];
    vsnprintf(what, sizeof what, fmt, ap);
    return io_fail(r->err, GDR_ERR_INPUT, "%s:%ld: %s", r->lines.name,
                   r->lines.lineno > 0 ? r->lines.lineno : 1, what);
}

enum gdr_status io_reader_fail(struct io_reader *r, const char *fmt, ...)
{
    enum gdr_status st;
    va_list ap;
    va_start(ap, fmt);
    st = io_reader_vfail(r, fmt, ap);
    va_end(ap);
    return st;
}

enum gdr_status io_reader_open(struct io_reader *r, FILE *stream, const char *name,
                               const char *who, struct gdr_error *err)
{
    char why[256];

    memset(r, 0, sizeof *r);
    r->err = err != NULL ? err : &r->local;
    if (stream == NULL) {
        if (name == NULL)
            return io_fail(r->err, GDR_ERR_INTERNAL, "%s: no stream and no name", who);
        r->opened = stream = fopen(name, "rb");
        if (stream == NULL)
            return io_fail(r->err, GDR_ERR_IO, "cannot open %s: %s", name,
                           io_strerror(errno, why, sizeof why));
    }
    if (name == NULL)
        name = "(stdin)";
    r->lines.name = name; /* for messages, even if the next steps fail */
    if (io_locale_enter(&r->locale) != GDR_OK)
        return io_fail(r->err, GDR_ERR_NOMEM, "out of memory reading %s", name);
    if (io_lines_init(&r->lines, stream, name, r->err) != GDR_OK)
        return r->err->status;
    return io_reader_room(r, 8);
}

enum gdr_status io_reader_begin(struct io_reader *r, FILE *stream, const char *name,
                                const char *who, struct gdr_error *err)
{
    enum gdr_status st = io_reader_open(r, stream, name, who, err);
    int rc;

    if (st != GDR_OK)
        return st;
    rc = io_reader_next(r);
    if (rc < 0)
        return r->err->status;
    if (rc == 0)
        return io_reader_fail(r, "the file has no header line (it is empty or all comments)");
    return GDR_OK;
}

enum gdr_status io_reader_room(struct io_reader *r, int n)
{
    char **grown;

    if (r->fields != NULL && n <= r->room)
        return GDR_OK;
    grown = gdr_realloc(r->fields, (size_t)(n + 1) * sizeof *grown);
    if (grown == NULL)
        return io_fail(r->err, GDR_ERR_NOMEM, "out of memory reading %s", r->lines.name);
    r->fields = grown;
    r->room = n;
    return GDR_OK;
}

int io_reader_next(struct io_reader *r)
{
    for (;;) {
        int rc = io_lines_next(&r->lines, r->err);
        if (rc <= 0)
            return rc;
        /* one slot more than the room, so a line with too many fields shows */
        r->nfields = io_fields(r->lines.line, r->fields, r->room + 1);
        if (r->nfields < 0) {
            io_reader_fail(r, "a field is longer than %d characters", IO_MAX_TOKEN);
            return -1;
        }
        if (r->nfields > 0)
            return 1;
    }
}

enum gdr_status io_reader_end(struct io_reader *r, const char *fmt, ...)
{
    enum gdr_status st;
    va_list ap;
    int rc = io_reader_next(r);

    if (rc <= 0)
        return rc < 0 ? r->err->status : GDR_OK;
    va_start(ap, fmt);
    st = io_reader_vfail(r, fmt, ap);
    va_end(ap);
    return st;
}

enum gdr_status io_reader_close(struct io_reader *r, enum gdr_status st)
{
    char why[256];

    if (r->opened != NULL && fclose(r->opened) != 0 && st == GDR_OK)
        st = io_fail(r->err, GDR_ERR_IO, "cannot read %s: %s", r->lines.name,
                     io_strerror(errno, why, sizeof why));
    r->opened = NULL;
    gdr_free(r->fields);
    r->fields = NULL;
    io_lines_free(&r->lines);
    io_locale_leave(&r->locale);
    return st;
}

const char *io_hint(const char *token)
{
    return strchr(token, ',') ? " (fields are separated by spaces or tabs, not commas)" : "";
}

enum gdr_status io_reader_count(struct io_reader *r, const char *token, const char *what,
                                long limit, long *value)
{
    int rc = io_parse_long(token, -LONG_MAX, LONG_MAX, value);
    if (rc == IO_NOT_NUMBER)
        return io_reader_fail(r, "the %s \"%s\" is not a whole number%s", what, token,
                              io_hint(token));
    if (rc == IO_RANGE || *value > limit)
        return io_reader_fail(r, "the %s %s is more than gdr accepts (at most %ld)", what,
                              token, limit);
    if (*value < 0)
        return io_reader_fail(r, "the %s %s is negative", what, token);
    return GDR_OK;
}

enum gdr_status io_reader_real(struct io_reader *r, const char *token, const char *item,
                               long number, const char *what, double *value)
{
    int rc = io_parse_real(token, value);

    if (rc == 0)
        return GDR_OK;
    if (rc == IO_RANGE)
        return io_reader_fail(r, "%s %ld: the %s %s is out of range", item, number, what,
                              token);
    return io_reader_fail(r, "%s %ld: the %s \"%s\" is not a number%s", item, number, what,
                          token, io_hint(token));
}

enum gdr_status io_reader_marker(struct io_reader *r, const char *token, const char *item,
                                 long number, int *value)
{
    long marker;
    int rc = io_parse_long(token, INT_MIN, INT_MAX, &marker);

    if (rc == IO_NOT_NUMBER)
        return io_reader_fail(r, "%s %ld: the boundary marker \"%s\" is not a whole "
                              "number%s", item, number, token, io_hint(token));
    if (rc == IO_RANGE)
        return io_reader_fail(r, "%s %ld: the boundary marker %s is out of range", item,
                              number, token);
    *value = (int)marker;
    return GDR_OK;
}

enum gdr_status io_reader_number(struct io_reader *r, const char *token, const char *item,
                                 const char *items, long count, int first, long *number)
{
    long expected = first + count;
    int rc = io_parse_long(token, -LONG_MAX, LONG_MAX, number);

    if (rc == IO_NOT_NUMBER)
        return io_reader_fail(r, "the %s number \"%s\" is not a whole number%s", item, token,
                              io_hint(token));
    if (rc == 0 && *number == expected)
        return GDR_OK;
    if (count == 0)
        return io_reader_fail(r, "the first %s is numbered %s; it must be %d, as the "
                              "vertices are numbered from %d", item, token, first, first);
    return io_reader_fail(r, "%s numbered %s, expected %ld (%s are numbered "
                          "consecutively)", item, token, expected, items);
}


int gdr_parse_real(const char *text, double *value)
{
    struct io_locale loc;
    if (text == NULL || io_locale_enter(&loc) != GDR_OK)
        return -1;
    size_t len = io_number_length(text);
    int rc = len > 0 && text[len] == '\0' ? io_parse_real(text, value) : IO_NOT_NUMBER;
    io_locale_leave(&loc);
    return rc;
}
