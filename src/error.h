/*
 * error.h - the bottom of the stack: how every module of the library fails.
 *
 * err_fail fills a struct gdr_error (which may be NULL) with a status and a
 * printf-style message and returns the status, so that a failing function
 * ends with `return err_fail(err, GDR_ERR_INPUT, "...", ...)`.  It depends on
 * nothing but gdr.h; every layer may call it.  run_fail and io_fail are its
 * older names, kept so the callers read as before.
 */
#ifndef GDR_ERROR_H
#define GDR_ERROR_H

#include <stddef.h>

#include "gdr.h"

enum gdr_status err_fail(struct gdr_error *err, enum gdr_status status, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The text of errno value `errnum`, thread-safely, in buf. */
const char *err_strerror(int errnum, char *buf, size_t size);

#define run_fail err_fail
#define io_fail err_fail
#define io_strerror err_strerror

#endif
