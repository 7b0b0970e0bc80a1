/*
 * strategy_list.h - the placement strategies -M knows, in one table.
 *
 * Every place that names strategies reads this table: the parser of -M and
 * its messages (options.c), the usage text of -h, the choice of the
 * strategy in the pipeline (gdr.c) and the rows of built-in functions
 * (place.c, where tests/unit/test_options.c checks that each built-in
 * letter has one).  Data only: no module below needs the functions.
 */
#ifndef GDR_STRATEGY_LIST_H
#define GDR_STRATEGY_LIST_H

/* How a strategy is provided. */
enum strategy_kind {
    STRATEGY_BUILTIN,   /* a row of place_table (place.c) */
    STRATEGY_SEEDED,    /* the same, and -M<letter> takes a seed */
    STRATEGY_ZONE,      /* zone.c's strategy, from --zone */
    STRATEGY_PLUGIN     /* a program's or plug-in's (-M@FILE, --strategy) */
};

/*
 * X(letter, synopsis, name, kind): the order is that of the messages and
 * of -h.  The synopsis is how -h writes the letter and its argument.
 */
#define STRATEGY_LIST(X)                                   \
    X('c', "c", "centre", STRATEGY_BUILTIN)                \
    X('o', "o", "off-centre", STRATEGY_BUILTIN)            \
    X('r', "r[seed]", "random", STRATEGY_SEEDED)           \
    X('z', "z", "zone", STRATEGY_ZONE)                     \
    X('g', "g", "optimised", STRATEGY_BUILTIN)             \
    X('@', "@FILE.so", "plug-in", STRATEGY_PLUGIN)

/* The default of -M, as a letter and as text. */
#define STRATEGY_DEFAULT 'o'
#define STRATEGY_DEFAULT_TEXT "o"

/* The synopses joined for -h, at compile time: "c, o, r[seed], ..., " */
#define STRATEGY_LIST_SYNOPSIS_(letter, synopsis, name, kind) synopsis ", "
#define STRATEGY_SYNOPSES STRATEGY_LIST(STRATEGY_LIST_SYNOPSIS_)

/* The kind of strategy `letter`, or -1 if -M has no such letter. */
static inline int strategy_kind(char letter)
{
#define STRATEGY_LIST_KIND_(l, synopsis, name, kind) \
    if (letter == (l))                               \
        return kind;
    STRATEGY_LIST(STRATEGY_LIST_KIND_)
#undef STRATEGY_LIST_KIND_
    return -1;
}

/* Does -M<letter> name a row of place_table? */
static inline int strategy_is_builtin(char letter)
{
    int k = strategy_kind(letter);
    return k == STRATEGY_BUILTIN || k == STRATEGY_SEEDED;
}

/* The letters -M takes as a letter (every row but the plug-in's, which
 * takes a file), in the table's order, into out; their number. */
static inline int strategy_letters(char out[16])
{
    int n = 0;
#define STRATEGY_LIST_LETTER_(l, synopsis, name, kind) \
    if (kind != STRATEGY_PLUGIN && n < 16)              \
        out[n++] = l;
    STRATEGY_LIST(STRATEGY_LIST_LETTER_)
#undef STRATEGY_LIST_LETTER_
    return n;
}

#endif
