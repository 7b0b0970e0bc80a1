/*
 * bench_driver.c - time one gdr_triangulate call (and optionally the .node
 * and .ele writers after it), or one whole program run, for tools/bench.py.
 *
 * Usage: bench_driver [-s SWITCHES] [-w OUTBASE] [-m] INPUT
 *        bench_driver -x PROGRAM [ARG...]
 *        bench_driver -t POINTS.f64 TRIANGLES.i32 MARKERS.i32 OUTBASE
 *   INPUT     POINTS.bin: 2N native doubles x0 y0 x1 y1 ... and nothing else
 *             (the Delaunay benchmark), or a Triangle .poly file (read with
 *             gdr_read_poly, which reads <base>.node itself when the .poly
 *             lists no vertices), or a .node file (gdr_read_node), or (-r)
 *             an .ele file: <base>.node, <base>.ele and, with -p,
 *             <base>.poly are read, as gdr reads them.
 *   SWITCHES  the switch string, parsed with gdr_options_parse exactly as
 *             Triangle's is by triangle.triangulate(); "Q" unless given.
 *   OUTBASE   after the call, also write OUTBASE.node and OUTBASE.ele with
 *             gdr_write_node / gdr_write_ele, timed separately.
 *   -m        after everything is timed, add the mesh's smallest angle in
 *             degrees ("min_angle", gdr_quality_compute) to the report.
 * A run that refinement stopped early (GDR_INCOMPLETE, exit 8 of gdr) still
 * reports, with "status": 8; other failures print the message and exit with
 * the status.
 *
 * -t times gdr's .node/.ele writers on a mesh made elsewhere (Triangle's,
 * dumped by tools/bench.py as raw native arrays: 2N doubles, 3T int32
 * 0-based corners, N int32 boundary markers) and prints
 *   {"seconds_write": W, "cpu_seconds_write": CW, "triangles": T, "points": N}:
 * the C-speed writer the benchmark charges Triangle's library call with
 * when Triangle's own program is not available (see tools/bench.py).
 *
 * Reading the input is not timed; the triangulating call is (CLOCK_MONOTONIC).
 * The driver records its peak resident set size just before the call, just
 * after it, and after the writers: the differences are the memory the call
 * (and the writers) added at their peak.  The peak is VmHWM from
 * /proc/self/status, the high-water mark of this program's own address
 * space; getrusage's ru_maxrss is only the fallback without /proc, because
 * on Linux it starts at the RSS of the process that forked us (execve keeps
 * it), which hides a small mesh's growth.  Points are read straight into the
 * array the library gets, so no freed buffer can hide part of the peak.
 *
 * Prints one JSON object on stdout:
 *   {"seconds": S, "seconds_write": W, "cpu_seconds": C, "cpu_seconds_write": CW,
 *    "triangles": T, "points": N,
 *    "output_points": M, "stopped": 0, "baseline_maxrss_kb": K0,
 *    "after_maxrss_kb": K1, "end_maxrss_kb": K2, "peak_source": "VmHWM",
 *    "status": 0, "min_angle": A, "phases": {"read": R, "delaunay": D,
 *    "segments": G, "carve": V, "refine": F, "export": E, "write": W}}
 * (the *_write figures are 0 without -w; cpu_ is CLOCK_PROCESS_CPUTIME_ID;
 * min_angle is -1 without -m; phases are wall seconds: reading the input,
 * then gdr_stats' phases of the call -- segments is segment recovery alone,
 * carve the holes, exterior and regions -- and the writers).
 *
 * -x runs PROGRAM with its arguments in a child (its stdout thrown away,
 * its stderr kept) and prints
 *   {"seconds": S, "cpu_seconds": C, "maxrss_kb": K, "status": X}:
 * wall time from fork to the end of waitpid, the child's user+system time
 * and its ru_maxrss.  This
 * small driver forks it, not bench.py, so the inherited RSS floor that
 * ru_maxrss starts from is this program's couple of megabytes, not Python's.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "gdr.h"

static double bench_clock(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double bench_now(void) { return bench_clock(CLOCK_MONOTONIC); }

/* CPU time, beside wall time: on a shared machine it is far less disturbed
 * by other processes competing for the cores. */
static double bench_cpu(void) { return bench_clock(CLOCK_PROCESS_CPUTIME_ID); }

static int bench_have_vmhwm = 1;

/* Peak resident set size so far, in kB: VmHWM, else ru_maxrss. */
static long bench_maxrss_kb(void)
{
    FILE *f = bench_have_vmhwm ? fopen("/proc/self/status", "r") : NULL;
    if (f != NULL) {
        char line[256];
        long kb = -1;
        while (kb < 0 && fgets(line, sizeof line, f) != NULL)
            if (strncmp(line, "VmHWM:", 6) == 0)
                kb = strtol(line + 6, NULL, 10);
        fclose(f);
        if (kb >= 0)
            return kb;
    }
    bench_have_vmhwm = 0;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

/* -x: run argv[0..] as a child; see the top comment. */
static int bench_exec(char **argv)
{
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "bench_driver: fork: %s\n", strerror(errno));
        return 1;
    }
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0)
            dup2(null, 1);
        execv(argv[0], argv);
        fprintf(stderr, "bench_driver: %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid) {
        fprintf(stderr, "bench_driver: waitpid: %s\n", strerror(errno));
        return 1;
    }
    double seconds = bench_now() - t0;
    /* POSIX has no wait4; with one child, RUSAGE_CHILDREN is that child */
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    double cpu = (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                 1e-6 * (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    printf("{\"seconds\": %.9f, \"cpu_seconds\": %.6f, \"maxrss_kb\": %ld, "
           "\"status\": %d}\n", seconds, cpu, ru.ru_maxrss, code);
    return 0;
}

/* Read a whole raw file of `size`-byte items; returns the item count, or -1
 * with a message printed.  *data is malloc'd. */
static long bench_slurp(const char *path, size_t size, void **data)
{
    FILE *f = fopen(path, "rb");
    long bytes = -1;
    *data = NULL;
    if (f != NULL && fseek(f, 0, SEEK_END) == 0)
        bytes = ftell(f);
    if (f != NULL)
        rewind(f);
    if (bytes < 0 || bytes % (long)size != 0 || (*data = malloc((size_t)bytes + 1)) == NULL ||
        fread(*data, 1, (size_t)bytes, f) != (size_t)bytes) {
        fprintf(stderr, "bench_driver: cannot read %s\n", path);
        if (f != NULL)
            fclose(f);
        free(*data);
        *data = NULL;
        return -1;
    }
    fclose(f);
    return bytes / (long)size;
}

/* -t: see the top comment. */
static int bench_write_given(char **argv)
{
    void *points, *triangles, *markers;
    long np = bench_slurp(argv[0], 2 * sizeof(double), &points);
    long nt = bench_slurp(argv[1], 3 * sizeof(int), &triangles);
    long nm = bench_slurp(argv[2], sizeof(int), &markers);
    if (np < 0 || nt < 0 || nm != np || np > 0x7fffffffL || nt > 0x7fffffffL)
        return 2;
    struct gdr_mesh m;
    struct gdr_options opts;
    struct gdr_error err;
    memset(&m, 0, sizeof m);
    gdr_options_init(&opts);
    m.npoints = (int)np;
    m.points = points;
    m.point_markers = markers;
    m.ntriangles = (int)nt;
    m.corners = 3;
    m.triangles = triangles;
    double c0 = bench_cpu(), t0 = bench_now();
    if (gdr_write_node(argv[3], &m, &opts, NULL, &err) != GDR_OK ||
        gdr_write_ele(argv[3], &m, &opts, NULL, &err) != GDR_OK) {
        fprintf(stderr, "bench_driver: %s\n", err.message);
        return 4;
    }
    double seconds = bench_now() - t0, cpu = bench_cpu() - c0;
    printf("{\"seconds_write\": %.9f, \"cpu_seconds_write\": %.9f, \"triangles\": %ld, "
           "\"points\": %ld}\n", seconds, cpu, nt, np);
    free(points);
    free(triangles);
    free(markers);
    return 0;
}

static int bench_ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* Read a raw file of doubles into in->points; returns 0, or -1 with a
 * message printed. */
static int bench_read_bin(const char *path, struct gdr_input *in)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "bench_driver: %s: %s\n", path, strerror(errno));
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0) {
        fprintf(stderr, "bench_driver: %s: cannot seek\n", path);
        fclose(f);
        return -1;
    }
    long bytes = ftell(f);
    rewind(f);
    if (bytes <= 0 || bytes % (long)(2 * sizeof(double)) != 0) {
        fprintf(stderr, "bench_driver: %s: %ld bytes is not a whole number of points\n",
                path, bytes);
        fclose(f);
        return -1;
    }
    long n = bytes / (long)(2 * sizeof(double));
    if (n > 0x7fffffffL) {
        fprintf(stderr, "bench_driver: %s: too many points (%ld)\n", path, n);
        fclose(f);
        return -1;
    }
    /* malloc'd like the readers' arrays, so gdr_input_free releases it */
    in->points = malloc((size_t)bytes);
    if (in->points == NULL || fread(in->points, 1, (size_t)bytes, f) != (size_t)bytes) {
        fprintf(stderr, "bench_driver: %s: cannot read %ld points\n", path, n);
        free(in->points);
        in->points = NULL;
        fclose(f);
        return -1;
    }
    fclose(f);
    in->npoints = (int)n;
    in->first_index = 0;
    return 0;
}

int main(int argc, char **argv)
{
    const char *switches = "Q", *outbase = NULL, *input = NULL;
    int min_angle = 0;
    if (argc > 2 && strcmp(argv[1], "-x") == 0)
        return bench_exec(argv + 2);
    if (argc == 6 && strcmp(argv[1], "-t") == 0)
        return bench_write_given(argv + 2);
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-s") == 0 && i + 1 < argc)
            switches = argv[++i];
        else if (strcmp(argv[i], "-m") == 0)
            min_angle = 1;
        else if (strcmp(argv[i], "-w") == 0 && i + 1 < argc)
            outbase = argv[++i];
        else if (input == NULL && argv[i][0] != '-')
            input = argv[i];
        else
            input = NULL, i = argc;         /* falls through to the usage */
    }
    if (input == NULL) {
        fprintf(stderr, "usage: bench_driver [-s SWITCHES] [-w OUTBASE] [-m] "
                        "POINTS.bin|INPUT.poly|INPUT.node\n"
                        "       bench_driver -x PROGRAM [ARG...]\n"
                        "       bench_driver -t POINTS.f64 TRIANGLES.i32 MARKERS.i32 OUTBASE\n");
        return 1;
    }

    struct gdr_options opts;
    struct gdr_error err;
    gdr_options_init(&opts);
    if (gdr_options_parse(&opts, switches, &err) != GDR_OK ||
        gdr_options_check(&opts, &err) != GDR_OK) {
        fprintf(stderr, "bench_driver: %s\n", err.message);
        return 1;
    }

    struct gdr_input in;
    memset(&in, 0, sizeof in);
    double read0 = bench_now();
    if (bench_ends_with(input, ".ele")) {
        /* -r: BASE.node, BASE.ele, and with -p BASE.poly (as gdr reads them) */
        char path[4096];
        size_t stem = strlen(input) - 4;
        if (stem + 6 > sizeof path) {
            fprintf(stderr, "bench_driver: %s: name too long\n", input);
            return 2;
        }
        memcpy(path, input, stem);
        strcpy(path + stem, ".node");
        enum gdr_status st = gdr_read_node(NULL, path, &in, &err);
        if (st == GDR_OK)
            st = gdr_read_ele(NULL, input, &in, &err);
        strcpy(path + stem, ".poly");
        if (st == GDR_OK && opts.poly)
            st = gdr_read_poly(NULL, path, &in, &err);
        if (st != GDR_OK) {
            fprintf(stderr, "bench_driver: %s\n", err.message);
            return 2;
        }
    } else if (bench_ends_with(input, ".node")) {
        if (gdr_read_node(NULL, input, &in, &err) != GDR_OK) {
            fprintf(stderr, "bench_driver: %s\n", err.message);
            return 2;
        }
    } else if (bench_ends_with(input, ".poly")) {
        if (gdr_read_poly(NULL, input, &in, &err) != GDR_OK) {
            fprintf(stderr, "bench_driver: %s\n", err.message);
            return 2;
        }
    } else if (bench_read_bin(input, &in) != 0) {
        return 2;
    }

    double seconds_read = bench_now() - read0;
    long before_kb = bench_maxrss_kb();
    struct gdr_mesh mesh;
    memset(&mesh, 0, sizeof mesh);
    double c0 = bench_cpu(), t0 = bench_now();
    enum gdr_status status = gdr_triangulate(&opts, &in, &mesh, &err);
    double seconds = bench_now() - t0, cpu = bench_cpu() - c0;
    long after_kb = bench_maxrss_kb();
    if (status != GDR_OK && status != GDR_INCOMPLETE) {
        fprintf(stderr, "bench_driver: %s\n", err.message);
        gdr_input_free(&in);
        return (int)status;
    }

    double seconds_write = 0.0, cpu_write = 0.0;
    if (outbase != NULL) {
        c0 = bench_cpu();
        t0 = bench_now();
        if (gdr_write_node(outbase, &mesh, &opts, NULL, &err) != GDR_OK ||
            gdr_write_ele(outbase, &mesh, &opts, NULL, &err) != GDR_OK) {
            fprintf(stderr, "bench_driver: %s\n", err.message);
            gdr_mesh_free(&mesh);
            gdr_input_free(&in);
            return (int)err.status;
        }
        seconds_write = bench_now() - t0;
        cpu_write = bench_cpu() - c0;
    }
    long end_kb = bench_maxrss_kb();
    double smallest = -1.0;
    if (min_angle) {
        struct gdr_quality q;
        gdr_quality_compute(&mesh, &q);
        smallest = q.smallest_angle;
    }
    printf("{\"seconds\": %.9f, \"seconds_write\": %.9f, \"cpu_seconds\": %.9f, "
           "\"cpu_seconds_write\": %.9f, \"triangles\": %d, "
           "\"points\": %d, \"output_points\": %d, \"stopped\": %d, "
           "\"baseline_maxrss_kb\": %ld, \"after_maxrss_kb\": %ld, "
           "\"end_maxrss_kb\": %ld, \"peak_source\": \"%s\", \"status\": %d, "
           "\"min_angle\": %.9g, \"phases\": {\"read\": %.9f, \"delaunay\": %.9f, "
           "\"segments\": %.9f, \"carve\": %.9f, \"refine\": %.9f, \"export\": %.9f, "
           "\"write\": %.9f}}\n",
           seconds, seconds_write, cpu, cpu_write, mesh.ntriangles, in.npoints, mesh.npoints,
           mesh.stats.stopped, before_kb, after_kb, end_kb,
           bench_have_vmhwm ? "VmHWM" : "ru_maxrss", (int)status, smallest, seconds_read,
           mesh.stats.seconds_construct, mesh.stats.seconds_segments - mesh.stats.seconds_carve,
           mesh.stats.seconds_carve, mesh.stats.seconds_refine, mesh.stats.seconds_export,
           seconds_write);
    gdr_mesh_free(&mesh);
    gdr_input_free(&in);
    return 0;
}
