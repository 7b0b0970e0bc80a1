#!/bin/sh
# same_bytes.sh - is a refactor byte-identical?  Runs two gdr binaries over
# the repository's inputs at many switch sets and compares every file each
# run writes, its exit status, stdout and stderr (timings filtered out).
#
#   tools/same_bytes.sh REF_GDR [NEW_GDR]        (NEW_GDR defaults to ./gdr)
#   SAME_BYTES_STDERR=0 tools/same_bytes.sh ...   (outputs only, not stderr)
#
# Make the reference from the commit before, e.g.
#   git archive HEAD | tar -x -C /tmp/ref && make -C /tmp/ref ./gdr
# Prints one line per difference and a summary; exit 1 on any difference.
set -u
ref=$(realpath "$1")
new=$(realpath "${2:-./gdr}")
repo=$(cd "$(dirname "$0")/.." && pwd)
stderr=${SAME_BYTES_STDERR:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=0
diffs=0

# Drop what varies from run to run: timings.
clean() {
    sed -e '/Seconds:/d' -e '/[0-9] s$/d' "$1"
}

# compare NAME SWITCHES INPUT_FILES... : run both binaries on copies of the
# inputs (the first file is the one named on the command line).
compare() {
    name=$1; sw=$2; shift 2
    for side in ref new; do
        rm -rf "$work/$side"; mkdir -p "$work/$side"
        for f in "$@"; do cp "$f" "$work/$side/"; done
    done
    arg=$(basename "$1")
    # a -r run refines the .1 mesh: name the base, not the file
    case "$sw" in -r*) arg=${arg%.node} ;; esac
    (cd "$work/ref" && "$ref" $sw $extra "$arg" >stdout 2>stderr; echo $? >status)
    (cd "$work/new" && "$new" $sw $extra "$arg" >stdout 2>stderr; echo $? >status)
    runs=$((runs + 1))
    for side in ref new; do
        clean "$work/$side/stderr" >"$work/$side/stderr.c"; rm "$work/$side/stderr"
        [ "$stderr" = 1 ] || rm "$work/$side/stderr.c"
    done
    if ! diff -r -q "$work/ref" "$work/new" >"$work/d" 2>&1; then
        diffs=$((diffs + 1))
        echo "DIFF: $name $sw $extra: $(tr '\n' ' ' <"$work/d" | sed "s|$work/||g")"
    fi
}

SWITCHES_POLY="-p -pq20 -pq30 -pq33 -pq30a0.01 -pq20e -pq30o2 -pq25n -pq20v -pq30Mc
-pq30Mr7 -pq30Mg -pq15Mo -pq30D -pq20Y -pq20YY -pq30S50 -pq20j -pq30A -pq20V -pc -pqs
-pq30Q -pq34 -pa -pq20a0.001"
SWITCHES_NODE="-q -q30 -q33 -q30a0.01 -e -n -v -Q -q20Mc -q30Mr3 -q25Mg -q30V -q30o2"

extra=""
for f in "$repo"/examples/*.poly "$repo"/examples/pslg/*.poly /work/shared/inputs/*.poly; do
    [ -f "$f" ] || continue
    for sw in $SWITCHES_POLY; do compare "$(basename "$f")" "$sw" "$f"; done
done
for f in "$repo"/examples/*.node; do
    for sw in $SWITCHES_NODE; do compare "$(basename "$f")" "$sw" "$f"; done
done

# -r: refine the reference's own -p / -q mesh with both binaries
for f in "$repo"/examples/gear.poly "$repo"/examples/lake.poly "$repo"/examples/pslg/areas.poly \
         "$repo"/examples/spiral.node; do
    base=$(basename "$f"); base=${base%.*}
    rm -rf "$work/seed"; mkdir -p "$work/seed"; cp "$f" "$work/seed/"
    case "$f" in *.poly) first=-pq20 ;; *) first=-q ;; esac
    (cd "$work/seed" && "$ref" -Q $first "$(basename "$f")" >/dev/null 2>&1)
    for sw in -rq30 -rpq30 -rq20a0.005 -rpq25e -ra -rq30V; do
        compare "$base.1 (-r)" "$sw" "$work/seed/$base.1.node" "$work/seed/$base.1.ele" \
            $(ls "$work/seed/$base.1.poly" 2>/dev/null)
    done
done

# the other writers: VTK (binary, ASCII, legacy), gmsh, PNG
for f in "$repo"/examples/gear.poly "$repo"/examples/pslg/areas.poly "$repo"/examples/lake.poly; do
    for sw in -pq30 -pq20a0.01A; do
        for extra in --vtk --vtk=ascii --vtk=legacy --msh --msh=4.1 --png=300x200; do
            compare "$(basename "$f")" "$sw" "$f"
        done
    done
done
extra=""

# -Mz with the example zone
mri="$repo/examples/mri"
for sw in -pq15a0.006Mz -pq20a0.004Mz -pq30Mz -pq25a0.01MzV; do
    extra="--zone=band.zone"
    compare head.poly "$sw" "$mri/head.poly" "$mri/band.zone" "$mri/slice.pgm"
    extra="--zone=slice.pgm@-1.28,-1.28,1.28,1.28"
    compare head.poly "$sw" "$mri/head.poly" "$mri/band.zone" "$mri/slice.pgm"
done
extra=""
compare head.poly -pq20Mz "$mri/head.poly"  # the error without a zone

echo "same_bytes: $runs runs, $diffs differing"
[ "$diffs" = 0 ]
