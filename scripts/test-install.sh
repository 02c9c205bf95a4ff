#!/bin/sh
# make check-install: install into a temporary prefix, compile and run a small C program against the
# installed engine with pkg-config, and run the installed program from another folder (the data
# must be found in PREFIX/share/hillwalk, not in the checkout).  Exits nonzero on the first failure.
set -eu
MAKE=${MAKE:-make}
BUILD=${BUILD:-build}
top=$(pwd)
tmp=$(mktemp -d /tmp/hillwalk-install-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail() { echo "check-install: FAIL: $*" >&2; exit 1; }

$MAKE --no-print-directory BUILD="$BUILD" PREFIX="$prefix" install >"$tmp/install.log" 2>&1 ||
    { cat "$tmp/install.log" >&2; fail "make install"; }
for f in bin/hillwalk bin/hillwalk-dds lib/pkgconfig/hillwalk.pc lib/libhillwalk_core.a include/hillwalk/model/walker.h \
         share/hillwalk/models/gh2010.yaml share/hillwalk/verify.yaml; do
    [ -e "$prefix/$f" ] || fail "$f not installed"
done
[ ! -e "$prefix/include/hillwalk/core/sim_internal.h" ] || fail "a private header was installed"
# the libraries carry machine code only (no LTO IR from a -flto build: another program's link would
# run LTO, and fail with another GCC version)
if objdump -h "$prefix/lib/libhillwalk_core.a" | grep -q '\.gnu\.lto_'; then
    fail "lib/libhillwalk_core.a carries LTO sections"
fi

# a C program of another project, built against the installed engine only
mkdir -p "$tmp/other"
cat >"$tmp/other/prog.c" <<'PROG'
#include <stdio.h>
#include <string.h>
#include "core/build.h"
#include "model/walker.h"
int main(int argc, char **argv)
{
    static hw_walker_model m;
    char err[1024];
    if (argc < 2 || hw_walker_model_load(&m, argv[1], NULL, err, sizeof err) != 0) {
        fprintf(stderr, "prog: %s\n", argc < 2 ? "model file?" : err);
        return 1;
    }
    m.duration = 0.3;
    hw_walker w;
    if (hw_walker_init(&w, &m, err, sizeof err) != 0 || hw_walker_run(&w) != 0) {
        fprintf(stderr, "prog: run failed\n");
        return 1;
    }
    hw_build_info b;
    hw_build_info_get(&b);
    printf("prog: %d samples, outcome %d, hillwalk %s\n", w.nrec, (int)w.outcome, b.version);
    hw_walker_deinit(&w);
    return 0;
}
PROG
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
cd "$tmp/other"
flags=$(pkg-config --cflags --libs hillwalk) || fail "pkg-config hillwalk"
${CC:-cc} -std=c11 -o prog prog.c $flags || fail "compiling against the installed engine: cc prog.c $flags"
datadir=$(pkg-config --variable=datadir hillwalk)
./prog "$datadir/models/gh2010.yaml" | grep -q 'prog: 301 samples' || fail "the linked program's walk"
echo "check-install: a C program linked with \$(pkg-config --cflags --libs hillwalk) walks 0.3 s"

# the installed program from another folder: defaults from share/hillwalk
cd "$tmp/other"
"$prefix/bin/hillwalk" --version | grep -q "^data: *$prefix/bin/../share/hillwalk" ||
    fail "--version does not name the installed data folder"
"$prefix/bin/hillwalk" simulate --duration 0.5 --out run --quiet >/dev/null || fail "simulate from another folder"
grep -q '"build"' run/summary.json || fail "summary.json without a build stamp"
grep -q "share/hillwalk/models/gh2010.yaml" run/summary.json || fail "simulate did not use the installed model"
"$prefix/bin/hillwalk" nsga2 --problem ZDT1 --pop 12 --generations 2 --workers 0 --quiet --out ns >/dev/null ||
    fail "nsga2 from another folder"
grep -q '"igd": [0-9]' ns/indicators.json || fail "nsga2 from another folder has no IGD (reference front not found)"
"$prefix/bin/hillwalk" verify --case walk >/dev/null || fail "hillwalk verify (installed)"
# the commands that need DDS are handed to the installed hillwalk-dds beside it
"$prefix/bin/hillwalk" worker --help 2>&1 | grep -q "usage: hillwalk worker" ||
    fail "hillwalk worker (handed to hillwalk-dds)"
# and fit (NLopt, loaded by hillwalk-dds): verify's fit case runs a fit with a local search
"$prefix/bin/hillwalk" verify --case fit >/dev/null || fail "hillwalk verify --case fit (handed to hillwalk-dds)"
# the one override: HILLWALK_DATA, used as given
if HILLWALK_DATA="$tmp/nothing" "$prefix/bin/hillwalk" simulate --duration 0.1 >"$tmp/o.txt" 2>&1; then
    fail "HILLWALK_DATA pointing nowhere was not used"
fi
grep -q "$tmp/nothing/models/gh2010.yaml" "$tmp/o.txt" || fail "the HILLWALK_DATA error does not name the path"
# the build tree's program from another folder: data/ beside build/
(cd / && "$top/$BUILD/hillwalk" simulate --duration 0.2 --out "$tmp/bt" --quiet >/dev/null) ||
    fail "build/hillwalk from another folder"
echo "check-install: PASS (installed, linked, run from $tmp/other and /)"
