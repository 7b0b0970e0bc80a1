/*
 * options.c - switch strings -> struct gdr_options, conflict checks, usage.
 *
 * Grammar (Triangle 1.6's): one argument such as "-pq30a0.01e" holds any
 * number of one-letter switches; q, a, S and d take a number glued on, o
 * takes the digit 2, M takes a strategy letter (and, for r, a seed; for @,
 * a plug-in file: the rest of the argument).  A
 * number is read greedily by the decimal syntax of io.h, and an 'e' belongs
 * to it only when a digit, or a sign and a digit, follows: "-a1e-5" is area
 * 1e-5, "-a1e" is area 1 and then switch -e.
 *
 * Every switch is one row of OPT_TABLE below: its letter, the kind of
 * argument it takes, how far this version implements it, its usage line,
 * and (for accepted-but-ignored switches) the note to send.  The parser
 * looks letters up in the table, and the usage text of gdr_usage() is
 * spliced together from the same rows at compile time, so the two cannot
 * disagree (tests/unit/test_options.c also checks them against each other).
 *
 * Error precedence.  gdr_options_parse() stops at the first usage error,
 * then reports a conflict among the switches parsed so far ("-rI", or "-I"
 * then "-r"); gdr_options_check(), run by the caller after every argument
 * has been parsed, reports one with a later argument.
 */
/* newlocale/uselocale, strerror_r, fdopen: POSIX.1-2008 (the Makefile sets it too) */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "gdr.h"
#include "reader.h"
#include "strategy_list.h"

enum opt_arg {
    ARG_NONE,     /* a plain letter */
    ARG_REAL,     /* optional real number: q, a */
    ARG_COUNT,    /* optional whole number >= 0: S */
    ARG_ORDER,    /* the digit 2: o2 */
    ARG_DELTAS,   /* required real [, real]: d */
    ARG_STRATEGY  /* required letter [seed]: M */
};

enum opt_state {
    ST_DONE,      /* implemented */
    ST_NOEFFECT,  /* accepted; a note says it changes nothing */
    ST_LIBRARY    /* only through the library API */
};

#define OPT_ONE_ALGORITHM "gdr has one construction algorithm"

/* X(letter, argument, state, synopsis padded to 14 columns, doc, note) */
#define OPT_TABLE(X)                                                          \
    X('p', ARG_NONE, ST_DONE, "-p            ",                            \
      "triangulate a planar straight line graph (.poly)", NULL)               \
    X('r', ARG_NONE, ST_DONE, "-r            ",                            \
      "refine a previous mesh (.node and .ele)", NULL)                        \
    X('q', ARG_REAL, ST_DONE, "-q[angle]     ",                            \
      "quality mesh: no angle below angle (default 20)", NULL)                \
    X('a', ARG_REAL, ST_DONE, "-a[area]      ",                            \
      "no triangle larger than area (bare -a: from input)", NULL)             \
    X('u', ARG_NONE, ST_LIBRARY, "-u            ",                           \
      "user-defined triangle test: library API only", NULL)                   \
    X('A', ARG_NONE, ST_DONE, "-A            ",                            \
      "assign regional attributes to triangles", NULL)                        \
    X('c', ARG_NONE, ST_DONE, "-c            ",                              \
      "enclose the convex hull with segments", NULL)                          \
    X('D', ARG_NONE, ST_DONE, "-D            ",                            \
      "conforming Delaunay: every triangle truly Delaunay", NULL)             \
    X('j', ARG_NONE, ST_DONE, "-j            ",                              \
      "leave out vertices no triangle uses", NULL)                            \
    X('e', ARG_NONE, ST_DONE, "-e            ",                              \
      "also write the edges (.edge)", NULL)                                   \
    X('v', ARG_NONE, ST_DONE, "-v            ",                              \
      "also write the Voronoi diagram (.v.node, .v.edge)", NULL)              \
    X('n', ARG_NONE, ST_DONE, "-n            ",                              \
      "also write the triangle neighbours (.neigh)", NULL)                    \
    X('g', ARG_NONE, ST_DONE, "-g            ",                              \
      "also write a Geomview file (.off)", NULL)                              \
    X('B', ARG_NONE, ST_DONE, "-B            ",                              \
      "no boundary markers in the output", NULL)                              \
    X('P', ARG_NONE, ST_DONE, "-P            ",                            \
      "no .poly output", NULL)                                                \
    X('N', ARG_NONE, ST_DONE, "-N            ",                              \
      "no .node output", NULL)                                                \
    X('E', ARG_NONE, ST_DONE, "-E            ",                              \
      "no .ele output", NULL)                                                 \
    X('I', ARG_NONE, ST_DONE, "-I            ",                              \
      "no iteration number in output names", NULL)                            \
    X('O', ARG_NONE, ST_DONE, "-O            ",                            \
      "ignore the holes of the .poly input", NULL)                            \
    X('X', ARG_NONE, ST_NOEFFECT, "-X            ",                          \
      "accepted; gdr is always exact",                                        \
      "switch -X has no effect: gdr always uses exact arithmetic")            \
    X('z', ARG_NONE, ST_DONE, "-z            ",                              \
      "number output items from zero", NULL)                                  \
    X('o', ARG_ORDER, ST_DONE, "-o2           ",                             \
      "second-order triangles with six nodes", NULL)                          \
    X('Y', ARG_NONE, ST_DONE, "-Y            ",                            \
      "no Steiner points on the boundary; -YY: on no segment", NULL)         \
    X('S', ARG_COUNT, ST_DONE, "-S[count]     ",                           \
      "add at most count Steiner points (bare -S: none)", NULL)                               \
    X('i', ARG_NONE, ST_NOEFFECT, "-i            ",                          \
      "accepted; " OPT_ONE_ALGORITHM,                                         \
      "switch -i has no effect: " OPT_ONE_ALGORITHM)                          \
    X('F', ARG_NONE, ST_NOEFFECT, "-F            ",                          \
      "accepted; " OPT_ONE_ALGORITHM,                                         \
      "switch -F has no effect: " OPT_ONE_ALGORITHM)                          \
    X('l', ARG_NONE, ST_NOEFFECT, "-l            ",                          \
      "accepted; " OPT_ONE_ALGORITHM,                                         \
      "switch -l has no effect: " OPT_ONE_ALGORITHM)                          \
    X('s', ARG_NONE, ST_DONE, "-s            ",                              \
      "force segments in by midpoint splits, not as constraints", NULL)       \
    X('C', ARG_NONE, ST_DONE, "-C            ",                              \
      "re-check the final mesh with exact arithmetic", NULL)                  \
    X('Q', ARG_NONE, ST_DONE, "-Q            ",                              \
      "quiet: report nothing but errors", NULL)                               \
    X('V', ARG_NONE, ST_DONE, "-V            ",                              \
      "verbose: statistics (-VV, -VVV: more)", NULL)                          \
    X('h', ARG_NONE, ST_DONE, "-h            ",                              \
      "print this help and exit", NULL)                                       \
    X('d', ARG_DELTAS, ST_DONE, "-d<d2>[,<d1>] ",                          \
      "GDR selection region parameters", NULL)                                \
    X('M', ARG_STRATEGY, ST_DONE, "-M<s>[seed]   ",                        \
      "placement strategy s: " STRATEGY_SYNOPSES "default " STRATEGY_DEFAULT_TEXT, NULL)

struct opt_switch {
    char letter;
    enum opt_arg arg;
    enum opt_state state;
    const char *note;
};

#define OPT_ROW(letter, arg, state, synopsis, doc, note) {letter, arg, state, note},
static const struct opt_switch opt_table[] = {OPT_TABLE(OPT_ROW)};
#define OPT_COUNT (sizeof opt_table / sizeof opt_table[0])

#define OPT_LINE(letter, arg, state, synopsis, doc, note) "  " synopsis doc "\n"
static const char opt_usage[] =
    "gdr " GDR_VERSION " - quality triangular meshes by Generalized Delaunay Refinement\n"
    "\n"
    "usage: gdr [-switches] input_file\n"
    "\n"
    "input_file is name.node, or name (name.node is read).  Switches combine,\n"
    "and numbers follow their letter without a space: gdr -q30a0.5e box.node\n"
    "The mesh is written to name.1.node and name.1.ele.\n"
    "\n"
    "switches:\n"
    OPT_TABLE(OPT_LINE)
    "\n"
    "See man gdr for the details, the file formats and the exit status.\n";

const char *gdr_usage(void) { return opt_usage; }

void gdr_options_init(struct gdr_options *opts)
{
    memset(opts, 0, sizeof *opts);
    opts->min_angle = 20.0;
    opts->max_area = 0.0;
    opts->max_steiner = GDR_UNLIMITED;
    opts->max_triangles = GDR_DEFAULT_MAX_TRIANGLES;
    opts->order = 1;
    opts->strategy = STRATEGY_DEFAULT;
    opts->seed = 1;
    opts->delta2 = opts->delta1 = 0.0;
    opts->deltas_given = 0;
    opts->message = NULL;
    opts->message_context = NULL;
}

static const struct opt_switch *opt_find(char letter)
{
    for (size_t i = 0; i < OPT_COUNT; i++)
        if (opt_table[i].letter == letter)
            return &opt_table[i];
    return NULL;
}

/* Scan the number at *p, if any: returns 0 and advances *p past it (found
 * is then 1), returns 0 with found 0 when no number starts there, or a
 * usage error naming the switch. */
static enum gdr_status opt_number(const char **p, char letter, double *value,
                                  int *found, struct gdr_error *err)
{
    size_t len = io_number_length(*p);
    char text[64];
    int rc;

    *found = 0;
    if (len == 0)
        return GDR_OK;
    if (len >= sizeof text)
        return io_fail(err, GDR_ERR_USAGE, "switch -%c: the number %.20s... is too long",
                       letter, *p);
    memcpy(text, *p, len);
    text[len] = '\0';
    /* "0x1p3": say why instead of "unknown switch -x" ('X' is a switch) */
    if ((*p)[len] == 'x' && (strcmp(text, "0") == 0 || strcmp(text, "+0") == 0 ||
                             strcmp(text, "-0") == 0))
        return io_fail(err, GDR_ERR_USAGE,
                       "switch -%c: hexadecimal numbers are not accepted", letter);
    rc = io_parse_real(text, value);
    if (rc == IO_RANGE)
        return io_fail(err, GDR_ERR_USAGE, "switch -%c: the number %s is out of range",
                       letter, text);
    if (rc != 0)
        return io_fail(err, GDR_ERR_USAGE, "switch -%c: %s is not a number", letter, text);
    *p += len;
    *found = 1;
    return GDR_OK;
}

/* The letters -M takes, for messages: "c, o, r, z or g" (not @, which
 * takes a file and has messages of its own), into text (no static state:
 * the parser runs in many threads at once). */
static const char *strategy_letter_list(char text[64])
{
    char letters[16];
    int n = strategy_letters(letters);
    size_t len = 0;
    text[0] = '\0';
    for (int i = 0; i < n && len < 64; i++)
        len += (size_t)snprintf(text + len, 64 - len, "%s%c",
                                i == 0 ? "" : i == n - 1 ? " or " : ", ", letters[i]);
    return text;
}

/* -M<letter>[seed], or -M@FILE[:ARG] (the rest of the string) */
static enum gdr_status opt_strategy(struct gdr_options *opts, const char **p,
                                    struct gdr_error *err)
{
    char s = **p;

    if (s == '@') {
        if ((*p)[1] == '\0' || (*p)[1] == ':')
            return io_fail(err, GDR_ERR_USAGE,
                           "switch -M@ needs a plug-in file: -M@./myplace.so[:argument]");
        opts->strategy = '@';
        opts->strategy_plugin = *p + 1;
        *p += strlen(*p);
        return GDR_OK;
    }

    char text[64];
    if (s == '\0')
        return io_fail(err, GDR_ERR_USAGE, "switch -M needs a strategy letter: %s",
                       strategy_letter_list(text));
    if (strategy_kind(s) < 0)
        return io_fail(err, GDR_ERR_USAGE, "switch -M: unknown strategy '%c' (use %s)", s,
                       strategy_letter_list(text));
    (*p)++;
    opts->strategy = s;
    if (**p >= '0' && **p <= '9') {
        unsigned long seed = 0;
        if (strategy_kind(s) != STRATEGY_SEEDED)
            return io_fail(err, GDR_ERR_USAGE,
                           "switch -M%c takes no number (only -Mr takes a seed)", s);
        while (**p >= '0' && **p <= '9') {
            unsigned d = (unsigned)(**p - '0');
            if (seed > (~0UL - d) / 10)
                return io_fail(err, GDR_ERR_USAGE, "switch -Mr: the seed is out of range");
            seed = seed * 10 + d;
            (*p)++;
        }
        opts->seed = seed;
    }
    return GDR_OK;
}

/* -d<delta2>[,<delta1>] */
static enum gdr_status opt_deltas(struct gdr_options *opts, const char **p,
                                  struct gdr_error *err)
{
    double d2, d1 = 0.0;
    int found;
    enum gdr_status st = opt_number(p, 'd', &d2, &found, err);

    if (st != GDR_OK)
        return st;
    if (!found)
        return io_fail(err, GDR_ERR_USAGE,
                       "switch -d needs a number: -d<delta2>[,<delta1>]");
    if (**p == ',') {
        (*p)++;
        st = opt_number(p, 'd', &d1, &found, err);
        if (st != GDR_OK)
            return st;
        if (!found)
            return io_fail(err, GDR_ERR_USAGE,
                           "switch -d needs a number after the comma: -d<delta2>,<delta1>");
    }
    if (d2 < 0.0 || d1 < 0.0)
        return io_fail(err, GDR_ERR_USAGE, "switch -d: the deltas must not be negative");
    opts->deltas_given = 1;
    opts->delta2 = d2;
    opts->delta1 = d1;
    return GDR_OK;
}

/* Set the fields of one switch whose argument is `value` (found says whether
 * a number was given). */
static enum gdr_status opt_apply(struct gdr_options *opts, char letter, double value,
                                 int found, struct gdr_error *err)
{
    switch (letter) {
    case 'p': opts->poly = 1; break;
    case 'r': opts->refine = 1; break;
    case 'q':
        opts->quality = 1;
        if (found) {
            if (!(value >= 0.0 && value < 60.0))
                return io_fail(err, GDR_ERR_USAGE,
                               "switch -q: the minimum angle must be at least 0 and "
                               "less than 60 degrees, not %g", value);
            opts->min_angle = value;
        }
        break;
    case 'a':
        /* -a<A> sets the global bound; a bare -a asks for the input's own
         * bounds (regional, or .area with -r); both may be given. */
        opts->area_limit = 1;
        if (found) {
            if (!(value > 0.0))
                return io_fail(err, GDR_ERR_USAGE,
                               "switch -a: the maximum area must be positive, not %g", value);
            opts->max_area = value;
        } else {
            opts->area_from_input = 1;
        }
        break;
    case 'u': opts->user_test = 1; break;
    case 'A': opts->regional_attributes = 1; break;
    case 'c': opts->convex_hull = 1; break;
    case 'D': opts->conforming_delaunay = 1; break;
    case 'j': opts->jettison = 1; break;
    case 'e': opts->edges = 1; break;
    case 'v': opts->voronoi = 1; break;
    case 'n': opts->neighbors = 1; break;
    case 'g': opts->off_file = 1; break;
    case 'B': opts->no_markers = 1; break;
    case 'P': opts->no_poly_output = 1; break;
    case 'N': opts->no_node_output = 1; break;
    case 'E': opts->no_ele_output = 1; break;
    case 'I': opts->no_iteration_number = 1; break;
    case 'O': opts->ignore_holes = 1; break;
    case 'X': opts->no_exact = 1; break;
    case 'z': opts->zero_based = 1; break;
    case 'o': opts->order = 2; break;
    case 'Y':
        if (opts->no_steiner_boundary < 2)
            opts->no_steiner_boundary++;
        break;
    case 'S':
        if (!found) {
            opts->max_steiner = 0; /* a bare -S reads as -S0 */
        } else {
            if (value < 0.0)
                return io_fail(err, GDR_ERR_USAGE,
                               "switch -S: the Steiner point count must not be negative");
            /* up to 2^53 every whole number is exact in a double */
            if (value > 9007199254740992.0 || value > (double)LONG_MAX ||
                (double)(long long)value != value)
                return io_fail(err, GDR_ERR_USAGE,
                               "switch -S needs a whole number of Steiner points, not %g",
                               value);
            opts->max_steiner = (long)value;
        }
        break;
    case 'i': opts->incremental = 1; break;
    case 'F': opts->sweepline = 1; break;
    case 'l': opts->no_alternating_cuts = 1; break;
    case 's': opts->split_segments = 1; break;
    case 'C': opts->check = 1; break;
    case 'Q': opts->quiet = 1; break;
    case 'V': opts->verbose++; break;
    case 'h': opts->help = 1; break;
    default:
        return io_fail(err, GDR_ERR_INTERNAL, "switch -%c has no field", letter);
    }
    return GDR_OK;
}

/* Switches that cannot go together; GDR_OK or GDR_ERR_USAGE. */
static enum gdr_status opt_conflicts(const struct gdr_options *opts, struct gdr_error *err)
{
    if (opts->refine && opts->no_iteration_number)
        return io_fail(err, GDR_ERR_USAGE,
                       "-r and -I conflict: without iteration numbers the refined mesh "
                       "would overwrite the mesh it is read from");
    return GDR_OK;
}

static enum gdr_status opt_unknown(const char *p, struct gdr_error *err)
{
    unsigned char c = (unsigned char)*p;
    if (c > 0x20 && c < 0x7f)
        return io_fail(err, GDR_ERR_USAGE, "unknown switch -%c", c);
    return io_fail(err, GDR_ERR_USAGE, "unknown switch character 0x%02x", c);
}

enum gdr_status gdr_options_parse(struct gdr_options *opts, const char *switches,
                                  struct gdr_error *err)
{
    struct io_locale loc;
    const char *p = switches;
    enum gdr_status st = GDR_OK;

    if (opts == NULL || switches == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_options_parse: NULL argument");
    if (p[0] == '-' && p[1] == '-')
        return io_fail(err, GDR_ERR_USAGE,
                       "unknown option %.40s (gdr switches are single letters, as in -h)", p);
    if (*p == '-')
        p++;
    if (io_locale_enter(&loc) != GDR_OK)
        return io_fail(err, GDR_ERR_NOMEM, "out of memory");

    while (*p != '\0' && st == GDR_OK) {
        const struct opt_switch *sw = opt_find(*p);
        char letter = *p;
        double value = 0.0;
        int found = 0;

        if (sw == NULL) {
            st = opt_unknown(p, err);
            break;
        }
        p++;
        switch (sw->arg) {
        case ARG_NONE:
            break;
        case ARG_REAL:
        case ARG_COUNT:
            st = opt_number(&p, letter, &value, &found, err);
            break;
        case ARG_ORDER:
            if (*p != '2' || (p[1] >= '0' && p[1] <= '9') || p[1] == '.')
                st = io_fail(err, GDR_ERR_USAGE,
                             "switch -o must be followed by 2 (-o2: second-order triangles)");
            else
                p++;
            break;
        case ARG_DELTAS:
            st = opt_deltas(opts, &p, err);
            break;
        case ARG_STRATEGY:
            st = opt_strategy(opts, &p, err);
            break;
        }
        if (st != GDR_OK)
            break;
        if (sw->arg != ARG_DELTAS && sw->arg != ARG_STRATEGY)
            st = opt_apply(opts, letter, value, found, err);
        if (st != GDR_OK)
            break;
        if (sw->state == ST_LIBRARY) {
            st = io_fail(err, GDR_ERR_USAGE,
                         "switch -%c is only available through the library API "
                         "(struct gdr_options.user_test)", letter);
        }
    }
    io_locale_leave(&loc);
    if (st != GDR_OK)
        return st;
    /* a conflict among the switches seen so far (gdr_options_check
     * repeats this once every argument is parsed) */
    if (opt_conflicts(opts, err) != GDR_OK)
        return GDR_ERR_USAGE;
    return GDR_OK;
}

enum gdr_status gdr_options_check(const struct gdr_options *opts, struct gdr_error *err)
{
    if (opts == NULL)
        return io_fail(err, GDR_ERR_INTERNAL, "gdr_options_check: NULL options");
    if (opt_conflicts(opts, err) != GDR_OK)
        return GDR_ERR_USAGE;
    /* Notes about accepted switches that change nothing: sent here, once each,
     * because only now is it known whether -Q came later on the command line. */
    if (opts->message != NULL && !opts->quiet) {
        const int given[] = {opts->no_exact, opts->incremental, opts->sweepline,
                             opts->no_alternating_cuts};
        const char letters[] = {'X', 'i', 'F', 'l'};
        for (size_t i = 0; i < sizeof letters; i++)
            if (given[i])
                opts->message(opts->message_context, opt_find(letters[i])->note);
    }
    return GDR_OK;
}
