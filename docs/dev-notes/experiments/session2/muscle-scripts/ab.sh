#!/bin/bash
# usage: ab.sh OLD NEW ROUNDS : alternate bench_driver (min of 3 unprofiled) and simulate (unprofiled)
cd /work/main
o=/tmp/mus/$1; n=/tmp/mus/$2; r=${3:-5}
for i in $(seq $r); do
  for d in $o $n; do
    b=$($d/bench_driver data/models/gh2010.yaml 3 2>&1 | grep "wall min" | sed 's/.*wall min \([0-9.]*\) s.*rhs \([0-9.]*\) jac \([0-9.]*\) lin \([0-9.]*\).*/\1 \2 \3 \4/')
    t=$($d/hillwalk simulate --quiet --out /tmp/mus/x_$(basename $d) 2>&1 | grep -o "wall [0-9.]* s" | awk '{print $2}')
    echo "$(basename $d) drv $b sim $t"
  done
done | tee /tmp/mus/ab_last.txt
python3 - <<'PY'
import collections
d=collections.defaultdict(list)
for l in open('/tmp/mus/ab_last.txt'):
    f=l.split(); d[f[0]].append([float(x) for x in (f[2],f[3],f[4],f[5],f[7])])
for k,v in d.items():
    m=[min(x[i] for x in v) for i in range(5)]
    print(f"{k}: bench_driver min wall {m[0]:.4f} (profiled rhs {m[1]:.3f} jac {m[2]:.3f} lin {m[3]:.3f}) | simulate wall {m[4]:.4f}  (n={len(v)})")
PY
