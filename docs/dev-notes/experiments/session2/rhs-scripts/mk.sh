#!/bin/bash
# usage: mk.sh NAME FILES... : HEAD + my listed working files, built in /tmp/rhs/tree, binaries to /tmp/rhs/NAME
set -e
name=$1; shift
cd /work/main
rm -rf /tmp/rhs/tree.new && mkdir -p /tmp/rhs/tree.new
git archive HEAD | tar -x -C /tmp/rhs/tree.new
for f in "$@"; do cp "$f" /tmp/rhs/tree.new/$f; done
rm -rf /tmp/rhs/tree && mv /tmp/rhs/tree.new /tmp/rhs/tree
cd /tmp/rhs/tree && make -j2 WERROR=1 build/hillwalk build/bench/bench_walk >/tmp/rhs/mk.log 2>&1 || { tail -20 /tmp/rhs/mk.log; exit 1; }
mkdir -p /tmp/rhs/$name && cp build/hillwalk build/bench/bench_walk /tmp/rhs/$name/
echo built $name
