/*
 * warn.c - the warnings of one run, by kind (warn.h).
 */
#include "warn.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* What a summary says of n > 1 instances, and which one it shows. */
static const struct {
    const char *many;
    const char *which;
} warn_text[WARN_NKINDS] = {
    [WARN_DUPLICATE_VERTEX] = {"input vertices duplicate others and are ignored", "the first"},
    [WARN_ZERO_SEGMENT] = {"segments have zero length and are ignored", "the first"},
    [WARN_DUPLICATE_SEGMENT] = {"segments duplicate others and are ignored", "the first"},
    [WARN_CROSSING] = {"segment crossings got a vertex each", "the first"},
    [WARN_OVERLAP] = {"segments overlap others; each shared part is kept once", "the first"},
    [WARN_HOLE] = {"holes are ignored", "the first"},
    [WARN_REGION] = {"regions are ignored", "the first"},
    [WARN_SMALL_ANGLE] = {"input angles are below 60 degrees: the triangles they force are "
                          "left below the angle bound", "the smallest"},
    [WARN_PRECISION] = {"times refinement reached the limit of double precision", "the first"},
    [WARN_UNMET] = {"times refinement ended with triangles below the bounds", "the first"},
};

void warn_init(struct warn *w, gdr_message_fn message, void *context, int list)
{
    memset(w, 0, sizeof *w);
    w->message = message;
    w->context = context;
    w->list = list;
}

void warn_add(struct warn *w, enum warn_kind k, double rank, const char *fmt, ...)
{
    if (!w->message)
        return;
    w->count[k]++;
    if (!w->list && w->count[k] > 1 && !(rank < w->rank[k]))
        return;
    char text[sizeof w->kept[0]];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (w->list) {
        w->message(w->context, text);
        return;
    }
    memcpy(w->kept[k], text, sizeof text);
    w->rank[k] = rank;
}

void warn_flush(struct warn *w)
{
    if (!w->message || w->list)
        return;
    for (int k = 0; k < WARN_NKINDS; k++) {
        if (w->count[k] == 1) {
            w->message(w->context, w->kept[k]);
        } else if (w->count[k] > 1) {
            char line[sizeof w->kept[0] + 200];
            snprintf(line, sizeof line, "%ld %s; %s: %s (-V lists each)", w->count[k],
                     warn_text[k].many, warn_text[k].which, w->kept[k]);
            w->message(w->context, line);
        }
        w->count[k] = 0;
    }
}
