#!/bin/sh
# usage: ab2.sh rounds tree... : each round runs every tree's bench_driver 3 (+5 profiled); min per tree
R=$1; shift
cd /work/main
for i in $(seq $R); do
  for t in "$@"; do
    BENCH_DRIVER_PROFILED=5 /tmp/d2/tree$t/build/bench/bench_driver data/models/gh2010.yaml 3 | awk -v t=$t '/wall min/{w=$4} /profiled min/{print t, w, $6, $8, $10, $12}'
  done
done | awk '{ k=$1; for (j=2;j<=6;j++) if (!((k,j) in m) || $j < m[k,j]) m[k,j]=$j; seen[k]=1 } END { for (k in seen) print k, "wall", m[k,2], "pwall", m[k,3], "rhs", m[k,4], "jac", m[k,5], "lin", m[k,6] }' | sort
