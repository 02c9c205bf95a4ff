#!/bin/bash
# usage: mk.sh NAME [FILES...] : HEAD + listed working files, built in /tmp/mus/tree, binaries to /tmp/mus/NAME
set -e
name=$1; shift
cd /work/main
rm -rf /tmp/mus/tree.new && mkdir -p /tmp/mus/tree.new
git archive HEAD | tar -x -C /tmp/mus/tree.new
for f in "$@"; do cp "$f" /tmp/mus/tree.new/$f; done
rm -rf /tmp/mus/tree && mv /tmp/mus/tree.new /tmp/mus/tree
cd /tmp/mus/tree && make -j2 WERROR=1 build/hillwalk build/bench/bench_walk build/bench/bench_driver >/tmp/mus/mk.log 2>&1 || { tail -20 /tmp/mus/mk.log; exit 1; }
mkdir -p /tmp/mus/$name && cp build/hillwalk build/bench/bench_walk build/bench/bench_driver /tmp/mus/$name/
echo built $name
