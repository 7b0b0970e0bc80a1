/*
 * reader.h - what gdr's readers, the zone reader and the switch parser
 * share (reader.c).
 *
 * Numbers.  gdr reads one number syntax everywhere (files and switches):
 *
 *     [+|-] ( digits [ . digits ] | . digits ) [ (e|E) [+|-] digits ]
 *
 * ("30", "-2.5E+3", ".5", "30.").  Hexadecimal floats, "inf" and "nan" are
 * not numbers; neither is anything that overflows a double.  An 'e' belongs
 * to the number only when a digit, or a sign and a digit, follows it, so
 * the switch string "a1e" is area 1 followed by switch -e, while "a1e-5" is
 * one number.  Conversion runs in the C locale whatever the program's locale
 * is (uselocale(): per thread, so the library stays free of global state).
 *
 * Lines.  io_lines reads a file in large chunks and hands out one physical
 * line at a time with its 1-based number, refusing NUL bytes and lines
 * longer than IO_MAX_LINE; io_fields splits a line at spaces, tabs and
 * carriage returns (so CRLF files read like LF files) and drops a '#'
 * comment.
 */
#ifndef GDR_READER_H
#define GDR_READER_H

#include <limits.h>
#include <locale.h>
#include <stdio.h>

#include "error.h"
#include "gdr.h"

/* Limits of the readers, checked before anything is allocated. */
#define IO_MAX_LINE 65536              /* bytes in one physical line */
#define IO_MAX_TOKEN 256               /* characters in one field */
#define IO_MAX_COUNT (INT_MAX / 4)     /* vertices, triangles, ... in one file */
#define IO_MAX_ATTRIBUTES 1024         /* attributes per vertex or triangle */

/* --- numbers ----------------------------------------------------------- */

/* Length of the decimal number that starts at s (grammar above), 0 if none. */
size_t io_number_length(const char *s);

/* The C numeric locale, entered for the duration of a read or a write. */
struct io_locale {
    locale_t c, saved;
};
/* Returns GDR_OK or GDR_ERR_NOMEM (newlocale failed). */
enum gdr_status io_locale_enter(struct io_locale *l);
void io_locale_leave(struct io_locale *l);

/* Convert the whole of s (a NUL-terminated token) to a double.  Returns 0,
 * IO_NOT_NUMBER when s is not exactly one number, or IO_RANGE when it
 * overflows.  Must run inside io_locale_enter/leave. */
#define IO_NOT_NUMBER 1
#define IO_RANGE 2
int io_parse_real(const char *s, double *value);

/* A whole number: [+|-]digits, within [lo, hi]; same return codes. */
int io_parse_long(const char *s, long lo, long hi, long *value);

/* --- lines and fields -------------------------------------------------- */

struct io_lines {
    FILE *stream;
    const char *name;       /* for messages */
    long lineno;            /* 1-based number of the line last returned */
    char *chunk;            /* raw bytes read from the stream */
    size_t chunk_len, chunk_pos;
    int at_eof;
    char *line;             /* the current line, NUL-terminated, no '\n' */
    size_t line_len, line_cap;
};

/* Prepare to read `stream`; GDR_OK or GDR_ERR_NOMEM. */
enum gdr_status io_lines_init(struct io_lines *r, FILE *stream,
                              const char *name, struct gdr_error *err);
/* Next physical line into r->line: 1, or 0 at end of file, or -1 with err
 * filled ("name:line: ..." for NUL bytes and overlong lines, GDR_ERR_IO for
 * a read error). */
int io_lines_next(struct io_lines *r, struct gdr_error *err);
void io_lines_free(struct io_lines *r);

/* Split `line` in place into at most `max` fields, dropping a '#' comment.
 * Returns the number of fields the line holds (which may exceed max; only
 * the first max are stored), or -1 if a field is longer than IO_MAX_TOKEN. */
int io_fields(char *line, char **fields, int max);

/* --- the reader frame (reader.c) -------------------------------------- */

/*
 * Every reader (.node, .poly, .ele, .area) runs in one frame: the file opened
 * by name or a stream given, the C locale entered, lines split into fields
 * with comments and blank lines skipped, and each fault reported as
 * "<name>:<line>: <what>" with GDR_ERR_INPUT.  Usage:
 *
 *     io_reader_open(&r, stream, name, "gdr_read_x", err);  -- then, if OK,
 *     while ((rc = io_reader_next(&r)) > 0) ... r.fields[0 .. r.nfields-1]
 *     st = io_reader_close(&r, st);   -- always, even after a failed open
 *
 * io_reader_begin opens and reads the header line in one step, and
 * io_reader_end checks that nothing follows the last section.
 */
struct io_reader {
    struct io_lines lines;
    struct gdr_error *err;      /* the caller's, or &local */
    struct gdr_error local;
    struct io_locale locale;
    FILE *opened;               /* the stream the reader opened, or NULL */
    char **fields;              /* the current line's fields */
    int nfields;                /* fields on the line (may exceed room) */
    int room;                   /* fields stored at most: fields[] has room + 1 */
};

/* GDR_OK, or err filled (GDR_ERR_IO: cannot open; GDR_ERR_NOMEM). */
enum gdr_status io_reader_open(struct io_reader *r, FILE *stream, const char *name,
                               const char *who, struct gdr_error *err);
/* io_reader_open, then the header line: GDR_OK with it the current line, or
 * r->err filled ("the file has no header line" when the file holds none). */
enum gdr_status io_reader_begin(struct io_reader *r, FILE *stream, const char *name,
                                const char *who, struct gdr_error *err);
/* Store up to n fields of each line (n + 1, so one too many shows). */
enum gdr_status io_reader_room(struct io_reader *r, int n);
/* The next line with fields: 1, or 0 at end of file, or -1 with r->err filled. */
int io_reader_next(struct io_reader *r);
/* At the end of the last section: GDR_OK if no line with fields follows,
 * else r->err filled, with the printf-style message if there is one. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
enum gdr_status io_reader_end(struct io_reader *r, const char *fmt, ...);
/* Close what the reader opened, free, leave the locale; returns st, or
 * GDR_ERR_IO if st was GDR_OK and closing the file failed. */
enum gdr_status io_reader_close(struct io_reader *r, enum gdr_status st);

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
enum gdr_status io_reader_fail(struct io_reader *r, const char *fmt, ...);

/* " (fields are separated by ... not commas)" when token holds a comma. */
const char *io_hint(const char *token);
/* A count on a header line: a whole number in [0, limit]. */
enum gdr_status io_reader_count(struct io_reader *r, const char *token, const char *what,
                                long limit, long *value);
/* A finite real of `item` `number`, e.g. ("hole", 3, "x coordinate"). */
enum gdr_status io_reader_real(struct io_reader *r, const char *token, const char *item,
                               long number, const char *what, double *value);
/* A boundary marker: any int. */
enum gdr_status io_reader_marker(struct io_reader *r, const char *token, const char *item,
                                 long number, int *value);
/* The number of the count-th (0-based) item of a list numbered from first. */
enum gdr_status io_reader_number(struct io_reader *r, const char *token, const char *item,
                                 const char *items, long count, int first, long *number);

#endif
