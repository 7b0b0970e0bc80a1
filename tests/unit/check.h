/*
 * check.h - a one-header test harness for gdr's C unit tests.
 *
 *   #include "check.h"
 *   static void test_something(void) { CHECK(1 + 1 == 2); CHECK_EQ_INT(f(), 3); }
 *   int main(void) { RUN(test_something); return check_report("predicates"); }
 *
 * A failed CHECK prints file:line and the expression and the test goes on, so
 * one run shows every failure.  check_report() prints the closing line
 * "<suite>: N passed, N failed" and returns the exit status (a failure, also
 * when no check ran).
 */
#ifndef GDR_TEST_CHECK_H
#define GDR_TEST_CHECK_H

#include <stdio.h>

static long check_passed_, check_failed_;

#define CHECK(cond)                                                          \
    do {                                                                     \
        if (cond) {                                                          \
            check_passed_++;                                                 \
        } else {                                                             \
            check_failed_++;                                                 \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
                    #cond);                                                  \
        }                                                                    \
    } while (0)

#define CHECK_EQ_INT(got, want)                                              \
    do {                                                                     \
        long long g_ = (long long)(got), w_ = (long long)(want);             \
        if (g_ == w_) {                                                      \
            check_passed_++;                                                 \
        } else {                                                             \
            check_failed_++;                                                 \
            fprintf(stderr, "%s:%d: %s is %lld, expected %lld\n", __FILE__,  \
                    __LINE__, #got, g_, w_);                                 \
        }                                                                    \
    } while (0)

#define RUN(test)                                                            \
    do {                                                                     \
        long before_ = check_failed_;                                        \
        test();                                                              \
        fprintf(stderr, "  %-40s %s\n", #test,                               \
                check_failed_ == before_ ? "ok" : "FAILED");                 \
    } while (0)

/* A suite that ran no check at all proves nothing: that fails too. */
static int check_report(const char *suite)
{
    printf("%s: %ld passed, %ld failed\n", suite, check_passed_, check_failed_);
    if (check_passed_ + check_failed_ == 0)
        fprintf(stderr, "%s: no check ran\n", suite);
    return check_failed_ || check_passed_ == 0 ? 1 : 0;
}

#endif
