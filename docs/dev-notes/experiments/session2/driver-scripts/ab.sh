#!/bin/sh
# usage: ab.sh A B rounds
A=$1; B=$2; R=${3:-5}
for i in $(seq $R); do
  for x in $A $B; do
    w=$($x data/models/gh2010.yaml 3 | sed -n 's/.*wall min \([0-9.]*\) s.*/\1/p')
    echo "$x $w"
  done
done | awk '{ if (!($1 in m) || $2 < m[$1]) m[$1] = $2; a[$1] = a[$1] " " $2 } END { for (k in m) print k, "min", m[k], "all", a[k] }'
