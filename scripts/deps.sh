#!/bin/sh
# hillwalk's Debian dependencies.  `deps.sh check` exits 0 when every header and tool is present;
# `deps.sh install` installs what is missing with apt-get (as root), or says what to install.
PKGS="build-essential pkg-config libsundials-dev libsuitesparse-dev libyaml-dev libnlopt-dev libcmocka-dev cyclonedds-dev cyclonedds-tools libmicrohttpd-dev clang"
# one file per package that proves it is installed
FILES="/usr/include/cvode/cvode.h /usr/include/sunlinsol/sunlinsol_klu.h /usr/include/suitesparse/klu.h
/usr/include/yaml.h /usr/include/nlopt.h /usr/include/cmocka.h /usr/include/dds/dds.h /usr/bin/idlc
/usr/include/microhttpd.h
/usr/bin/clang"

# libFuzzer's runtime (make fuzz) is in a package named after clang's major version, which clang
# only recommends
fuzzer_rt() {
  command -v clang >/dev/null 2>&1 || return 0
  v=$(clang -dumpversion | cut -d. -f1)
  ls /usr/lib/llvm-"$v"/lib/clang/*/lib/linux/libclang_rt.fuzzer-*.a >/dev/null 2>&1 || echo "libclang-rt-$v-dev"
}

missing() {
  for f in $FILES; do [ -e "$f" ] || echo "$f"; done
  fuzzer_rt
  command -v pkg-config >/dev/null 2>&1 || echo pkg-config
  command -v cc >/dev/null 2>&1 || echo cc
}

case "$1" in
  check)
    [ -z "$(missing)" ] ;;
  install)
    m=$(missing)
    [ -z "$m" ] && { echo "deps: all Debian packages present"; exit 0; }
    echo "deps: missing: $(echo $m | tr '\n' ' ')"
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
      export DEBIAN_FRONTEND=noninteractive
      apt-get update -q && apt-get install -y -q --no-install-recommends $PKGS || {
        echo "deps: apt-get failed; install these Debian packages: $PKGS" >&2; exit 1; }
      rt=$(fuzzer_rt)
      [ -z "$rt" ] || apt-get install -y -q --no-install-recommends $rt || {
        echo "deps: apt-get failed; install the Debian package $rt" >&2; exit 1; }
    else
      echo "deps: run as root, or install these Debian packages yourself:" >&2
      echo "      sudo apt-get install $PKGS" >&2
      exit 1
    fi ;;
  *) echo "usage: deps.sh check|install" >&2; exit 2 ;;
esac
