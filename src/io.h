/*
 * io.h - pieces shared by gdr's file readers and writers (the number
 * syntax, lines and the reader frame are in reader.h, which this includes).
 *
 * Safe output.  io_out writes "<base><ext>" through a temporary file
 * "<base><ext>.XXXXXX" in the same folder and renames it into place only
 * when every write and the close succeeded, so a failed run never leaves a
 * half-written mesh behind.  The first failure is remembered and reported
 * once by io_out_close().
 */
#ifndef GDR_IO_H
#define GDR_IO_H

#include <stdio.h>

#include "gdr.h"
#include "reader.h"

/* The vertex section of a .node or .poly file, whose header line is the
 * current line of r: fills npoints, nattributes, first_index, points,
 * attributes and point_markers of `in` (which holds none on entry) and reads
 * exactly npoints vertex lines.  *nmarkers gets the header's marker count. */
enum gdr_status io_read_vertices(struct io_reader *r, struct gdr_input *in, int *nmarkers);

/* --- safe output ------------------------------------------------------- */

struct io_out {
    FILE *f;
    char *path;             /* final name */
    char *tmp;              /* temporary name in the same folder */
    char *buf;              /* stdio buffer */
    int error;              /* first errno seen, 0 while all is well */
    int to_stdout;          /* base "-": writing to standard output */
    struct io_locale locale;
};

/* Create the temporary file for "<base><ext>"; base "-" writes to standard
 * output instead (no temporary file: a pipe is never half-renamed).  GDR_OK, or GDR_ERR_IO /
 * GDR_ERR_NOMEM with err filled and nothing left on disk. */
enum gdr_status io_out_open(struct io_out *o, const char *base,
                            const char *ext, struct gdr_error *err);
#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 2, 3)))
#endif
void io_out_printf(struct io_out *o, const char *fmt, ...);
/* Print a double in "%.17g" (shortest text that reads back exactly is not
 * required: %.17g always round-trips and is what Triangle prints). */
void io_out_real(struct io_out *o, const char *prefix, double x);
/* Close and rename into place; on any failure (now or earlier) remove the
 * temporary file and return GDR_ERR_IO naming the file and errno text. */
enum gdr_status io_out_close(struct io_out *o, struct gdr_error *err);
/* Give up: close and remove the temporary file. */
void io_out_abort(struct io_out *o);

#endif
