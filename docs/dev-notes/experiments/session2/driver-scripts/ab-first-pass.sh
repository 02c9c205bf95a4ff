#!/bin/bash
# usage: ab.sh ROUNDS DIR_A DIR_B  -- alternate bench_driver (3 inner rounds each) in two trees
R=$1; A=$2; B=$3
for r in $(seq $R); do
  (cd $A && build/bench/bench_driver data/models/gh2010.yaml 3 | grep -E "wall min" | sed "s|^|A |")
  (cd $B && build/bench/bench_driver data/models/gh2010.yaml 3 | grep -E "wall min" | sed "s|^|B |")
done
