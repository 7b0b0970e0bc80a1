/*
 * error.c - the bottom of the stack: how every module fails (error.h).
 */
/* strerror_r: POSIX.1-2008 (the Makefile sets it too) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include "error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

enum gdr_status err_fail(struct gdr_error *err, enum gdr_status status, const char *fmt, ...)
{
    if (err != NULL) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}

const char *err_strerror(int errnum, char *buf, size_t size)
{
    /* the XSI strerror_r (what _POSIX_C_SOURCE selects): thread-safe */
    if (strerror_r(errnum, buf, size) != 0)
        snprintf(buf, size, "error %d", errnum);
    return buf;
}
