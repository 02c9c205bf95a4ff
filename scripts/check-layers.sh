#!/usr/bin/env bash
# hillwalk layering check (make check-layers; run in CI).  Fails, naming file:line, when
#   1. an #include "dir/x.h" points upward or sideways against the module order
#        core <- muscle, contact, control <- model <- gait <- study <- report, dds <- apps
#      (a module includes its own folder and folders of a lower rank only; muscle, contact and control
#      share a rank and do not include each other, nor do report and dds);
#   2. nsga2 includes anything of the physics (it may include nsga2/ and core/hw.h only), or a module
#      below study includes nsga2 (a study may use it; model, gait and the laws may not);
#   3. anything but apps includes dds/ (dds publishes walks, their gait summaries and nsga2 progress:
#      it may include everything below report, and nsga2);
#   4. a private header (*internal.h) is included from outside its folder (test/ may);
#   5. a third-party header is included outside the one place that wraps it: SUNDIALS and KLU in
#      core/sim*.c and core/sim_internal.h (and the integrator's white-box tests test/test_sim*.c,
#      which compare its kernels with the library's), libyaml in core/doc.c, Cyclone DDS in dds/
#      (and test/test_dds_ros2.c, a subscriber of the ROS 2 types),
#      libmicrohttpd in dds/http.c, NLopt in study/, cmocka in test/;
#   6. prosthesis/ (the stand-alone prosthesis controller) includes anything but prosthesis/ and the
#      C headers <math.h>, <stddef.h>, <stdint.h>, <float.h>, <limits.h>, or its library needs a
#      symbol outside libm (and memcpy, memmove, memset, memcmp, which every C compiler may emit);
# and 7. links the nsga2 test programs against libnsga2.a and core/hw.o alone (no libcore.a, no
#      SUNDIALS, no NLopt or libyaml): nsga2 must need nothing of the physics.
# test/ and bench/ may include every module.  Usage: scripts/check-layers.sh [--no-link]
# (BUILD, CC as for make).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD=${BUILD:-build}
CC=${CC:-cc}
LINK=1
[ "${1:-}" = "--no-link" ] && LINK=0

declare -A RANK=([prosthesis]=0 [core]=0 [muscle]=1 [contact]=1 [control]=1 [model]=2 [gait]=3 [study]=4
                 [report]=5 [dds]=5 [apps]=6)
ORDER="core <- muscle, contact, control <- model <- gait <- study <- report, dds <- apps"

fail=0
bad() { # file line message
    echo "$1:$2: $3" >&2
    fail=1
}

# Which folders may `from` (a module folder, test or bench) include?  Prints nothing if allowed,
# else the reason.
# May `from` (a module folder, test or bench) include `path` of folder `to`?  REASON is empty if it
# may, else why not.
why_not() {
    local from=$1 to=$2 path=$3
    REASON=
    [ "$from" = "$to" ] && return 0
    case $from in test | bench) return 0 ;; esac
    case $from in
    prosthesis)
        REASON="prosthesis/ is stand-alone: it may include prosthesis/ only"
        return 0 ;;
    nsga2)
        [ "$path" = core/hw.h ] && return 0
        REASON="nsga2 depends on nothing of the physics: it may include nsga2/ and core/hw.h only"
        return 0 ;;
    esac
    case $to in
    nsga2)
        if [ -n "${RANK[$from]:-}" ] && [ "${RANK[$from]}" -ge "${RANK[study]}" ]; then return 0; fi
        REASON="only study, report and apps may use nsga2 ($from is below study)"
        return 0 ;;
    dds)
        [ "$from" = apps ] && return 0
        REASON="only apps may include dds/ ($ORDER)"
        return 0 ;;
    esac
    if [ -z "${RANK[$from]:-}" ]; then
        REASON="folder $from/ has no place in the module order ($ORDER)"
        return 0
    fi
    if [ -z "${RANK[$to]:-}" ]; then
        REASON="$to/ is not a library module ($ORDER)"
        return 0
    fi
    if [ "${RANK[$to]}" -ge "${RANK[$from]}" ]; then
        local dir=upward
        [ "${RANK[$to]}" -eq "${RANK[$from]}" ] && dir=sideways
        REASON="$from may not include $to ($dir; the order is $ORDER)"
    fi
}

# May `file` include the third-party header `hdr`?  REASON is empty if it may, else the rule.
third_party() {
    local file=$1 hdr=$2
    REASON=
    case $file in
    prosthesis/*)
        case $hdr in math.h | stddef.h | stdint.h | float.h | limits.h) return 0 ;; esac
        REASON="prosthesis/ needs nothing beyond libm: <math.h>, <stddef.h>, <stdint.h>, <float.h>, <limits.h> only"
        return 0 ;;
    esac
    case $hdr in
    cvode/* | cvodes/* | arkode/* | ida/* | nvector/* | sundials/* | sunlinsol/* | sunmatrix/* | \
        sunnonlinsol/* | klu.h | btf.h | amd.h | colamd.h | suitesparse/*)
        case $file in core/sim*.c | core/sim_internal.h | test/test_sim*.c) return 0 ;; esac
        REASON="SUNDIALS/KLU headers belong in core/sim*.c only (and the integrator's white-box tests, test/test_sim*.c)" ;;
    yaml.h)
        [ "$file" = core/doc.c ] && return 0
        REASON="libyaml belongs in core/doc.c only" ;;
    dds/* | ddsc/* | ddsrt/* | ddsi/* | dds.h)
        case $file in dds/* | test/test_dds_ros2.c) return 0 ;; esac
        REASON="Cyclone DDS headers belong in dds/ only (and the ROS 2 test's subscriber, test/test_dds_ros2.c)" ;;
    microhttpd.h)
        [ "$file" = dds/http.c ] && return 0
        REASON="libmicrohttpd belongs in dds/http.c only" ;;
    nlopt.h)
        case $file in study/*.c) return 0 ;; esac
        REASON="NLopt belongs in study/ only" ;;
    cmocka.h)
        case $file in test/*) return 0 ;; esac
        REASON="cmocka belongs in test/ only" ;;
    esac
}

files=$(find prosthesis core muscle contact control model gait study report nsga2 dds apps test bench \
             -name '*.[ch]' 2>/dev/null | sort)
for f in $files; do
    from=${f%%/*}
    while IFS=: read -r line text; do
        if [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([^\"]+)\" ]]; then
            path=${BASH_REMATCH[1]}
            if [[ $path != */* ]]; then
                # dds/: the types idlc generates from dds/*.idl into $(BUILD)/dds/gen
                # (and test/test_dds_ros2.c's subscriber of dds/ros2_msgs.idl)
                if { [ "$from" = dds ] || [ "$f" = test/test_dds_ros2.c ]; } && [ -f "dds/${path%.h}.idl" ]; then continue; fi
                bad "$f" "$line" "#include \"$path\": project headers are included as \"folder/file.h\""
                continue
            fi
            to=${path%%/*}
            why_not "$from" "$to" "$path"
            [ -n "$REASON" ] && bad "$f" "$line" "#include \"$path\": $REASON"
            base=${path##*/}
            if [[ $base == *internal.h ]] && [ "$from" != "$to" ] && [ "$from" != test ]; then
                bad "$f" "$line" "#include \"$path\": a private header of $to/ (only $to/ and test/ may include it)"
            fi
        elif [[ $text =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<([^\>]+)\> ]]; then
            hdr=${BASH_REMATCH[1]}
            third_party "$f" "$hdr"
            [ -n "$REASON" ] && bad "$f" "$line" "#include <$hdr>: $REASON"
        fi
    done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$f" || true)
done

if [ "$fail" -ne 0 ]; then
    echo "check-layers: include order violated (see above)" >&2
    exit 1
fi
echo "check-layers: includes follow $ORDER; third-party headers stay behind their wrappers"

[ "$LINK" -eq 1 ] || exit 0

# prosthesis/: every undefined symbol of its library is libm's (or one of the four memory functions
# a compiler may emit for a struct copy or clear)
make --no-print-directory -s BUILD="$BUILD" "$BUILD/libprosthesis.a"
libm=$(${CC} -print-file-name=libm.so.6)
[ -f "$libm" ] || libm=$(ldconfig -p 2>/dev/null | awk '/libm\.so\.6 /{print $NF; exit}')
mathsyms=$(nm -D --defined-only "$libm" 2>/dev/null | awk '{sub(/@.*/, "", $3); print $3}' | sort -u)
pbad=0
for s in $(nm -u "$BUILD/libprosthesis.a" | awk '$1 == "U" {print $2}' | sort -u); do
    case $s in memcpy | memmove | memset | memcmp) continue ;; esac
    if ! grep -qx "$s" <<<"$mathsyms"; then
        echo "$BUILD/libprosthesis.a: needs $s, which is not in libm: prosthesis/ must depend on libm alone" >&2
        pbad=1
    fi
done
[ "$pbad" -eq 0 ] || exit 1
echo "check-layers: libprosthesis.a needs nothing beyond libm"

# nsga2's tests linked without the physics: only libnsga2.a, core/hw.o (status codes and asserts)
# and the test helpers that do not touch a model.
tests=$(ls test/test_nsga2*.c | sed "s|^test/\(.*\)\.c$|$BUILD/test/\1.o|")
utils=$(ls test/util_*.c | sed "s|^test/\(.*\)\.c$|$BUILD/test/\1.o|")
make --no-print-directory -s BUILD="$BUILD" "$BUILD/libnsga2.a" "$BUILD/core/hw.o" $tests $utils
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# every member of libnsga2.a, including those no test pulls in: its undefined project symbols must
# be defined in libnsga2.a or core/hw.o
nm -g --defined-only "$BUILD/libnsga2.a" "$BUILD/core/hw.o" 2>/dev/null | awk 'NF == 3 {print $3}' |
    sort -u >"$tmp/defined"
nm -u "$BUILD/libnsga2.a" | awk '$1 == "U" && $2 ~ /^hw_/ {print $2}' | sort -u >"$tmp/needed"
missing=$(comm -23 "$tmp/needed" "$tmp/defined")
if [ -n "$missing" ]; then
    for s in $missing; do
        echo "$BUILD/libnsga2.a: needs $s, which is neither in nsga2/ nor in core/hw.c" >&2
    done
    exit 1
fi
ar rcs "$tmp/libtestutil.a" $utils
cmocka=$(pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
for o in $tests; do
    name=$(basename "$o" .o)
    if ! $CC -fno-lto -o "$tmp/$name" "$o" "$tmp/libtestutil.a" "$BUILD/libnsga2.a" "$BUILD/core/hw.o" \
        $cmocka -lm -lpthread 2>"$tmp/$name.log"; then
        sed 's/^/    /' "$tmp/$name.log" >&2
        echo "test/$name.c:1: does not link against libnsga2.a + core/hw.o alone: nsga2 (or this test) needs the physics" >&2
        exit 1
    fi
done
echo "check-layers: $(echo $tests | wc -w) nsga2 test programs link against libnsga2.a + core/hw.o alone (no SUNDIALS)"
