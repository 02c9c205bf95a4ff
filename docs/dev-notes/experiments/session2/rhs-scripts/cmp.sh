#!/bin/sh
d=$1; rc=0
for f in gait_cycle.csv timeseries.csv events.csv grf.mot kinematics.sto; do
  cmp -s /tmp/rhs/out_base/$f $d/$f && echo "same $f" || { echo "DIFF $f"; rc=1; }
done
filt() { grep -v '"wall\|real_time\|"profile_s' $1 | sed 's/"history_snapshots": [0-9]*/"history_snapshots": N/'; }
filt /tmp/rhs/out_base/summary.json > /tmp/rhs/s0.json; filt $d/summary.json > /tmp/rhs/s1.json
cmp -s /tmp/rhs/s0.json /tmp/rhs/s1.json && echo "same summary.json (but wall, profile, snapshot count)" || { echo "DIFF summary.json"; diff /tmp/rhs/s0.json /tmp/rhs/s1.json; rc=1; }
exit $rc
