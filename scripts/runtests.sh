#!/bin/sh
# Runs every test binary given (each a cmocka suite), keeps going past failures, prints a summary and
# exits nonzero if any failed.  Tests run from the repository root; HILLWALK names the CLI binary.
# DDS runs on loopback only: CYCLONEDDS_URI always names test/data/cyclonedds-loopback.xml here.
CYCLONEDDS_URI="file://$(pwd)/test/data/cyclonedds-loopback.xml"; export CYCLONEDDS_URI
pass=0; fail=0; failed=""
for t in "$@"; do
  echo "=== $t"
  if "$t"; then pass=$((pass + 1)); else fail=$((fail + 1)); failed="$failed $t"; fi
done
echo
echo "==== test summary: $pass suite(s) passed, $fail suite(s) failed${failed:+:$failed}"
[ "$fail" -eq 0 ]
