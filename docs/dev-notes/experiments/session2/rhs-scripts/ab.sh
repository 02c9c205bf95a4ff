#!/bin/bash
# usage: ab.sh OLD_DIR NEW_DIR ROUNDS : alternate simulate (unprofiled) and bench (profiled, KLU)
cd /work/main
o=$1; n=$2; r=${3:-5}
for i in $(seq $r); do
  for d in $o $n; do
    /usr/bin/time -o /tmp/rhs/tm -f "%e %U" $d/hillwalk simulate --quiet --out /tmp/rhs/x_$(basename $d) >/dev/null 2>&1; t=$(cat /tmp/rhs/tm)
    b=$(BENCH_WALK_KLU_ONLY=1 $d/bench_walk 2>&1 | grep "^klu" | sed 's/.*wall \([0-9.]*\) s.*rhs \([0-9.]*\) jac \([0-9.]*\) lin \([0-9.]*\).*/\1 \2 \3 \4/')
    echo "$(basename $d) sim $t bench $b"
  done
done | tee /tmp/rhs/ab_last.txt
python3 - <<'PY'
import collections
d=collections.defaultdict(list)
for l in open('/tmp/rhs/ab_last.txt'):
    f=l.split(); d[f[0]].append([float(x) for x in (f[2],f[3],f[5],f[6],f[7],f[8])])
for k,v in d.items():
    m=[min(x[i] for x in v) for i in range(6)]
    print(f"{k}: min sim wall {m[0]:.3f} user {m[1]:.3f} | bench wall {m[2]:.3f} rhs {m[3]:.3f} jac {m[4]:.3f} lin {m[5]:.3f}  (n={len(v)})")
PY
