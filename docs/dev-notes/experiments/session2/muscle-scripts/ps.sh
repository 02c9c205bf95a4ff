#!/bin/bash
# usage: ps.sh OLD NEW ROUNDS : alternating perf stat -r 3 task-clock of simulate (ms), min per build
cd /work/main
for i in $(seq ${3:-5}); do for d in $1 $2; do
  v=$(perf stat -x, -e task-clock -r 3 /tmp/mus/$d/hillwalk simulate --quiet --out /tmp/mus/xs_$d 2>&1 >/dev/null | grep task-clock | cut -d, -f1)
  echo "$d $v"; done; done > /tmp/mus/ps_last.txt
python3 -c "
import collections;d=collections.defaultdict(list)
for l in open('/tmp/mus/ps_last.txt'):
    f=l.split(); d[f[0]].append(float(f[1]))
for k,v in d.items(): print(k,'task-clock ms: min %.1f median %.1f'%(min(v),sorted(v)[len(v)//2]),'n=%d'%len(v))
"
