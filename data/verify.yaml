# hillwalk verify: the result hashes of the shipped reference cases (apps/cmd_verify.c says what
# each hash covers).  A change that is meant to change results updates them: run
# `hillwalk verify --print` and commit its output here, saying why in the commit message.
cases:
  walk: "c64585e9e9875d97 5a2b916d5203e746"
  fit: "b7ae18747d5ac068"
  nsga2: "8fbb52a5282a3a46"
