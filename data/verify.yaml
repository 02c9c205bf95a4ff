# hillwalk verify: the result hashes of the shipped reference cases (apps/cmd_verify.c says what
# each hash covers).  A change that is meant to change results updates them: run
# `hillwalk verify --print` and commit its output here, saying why in the commit message.
cases:
  walk: "cb81033f1a39cb0d 247dd9a89d53fa5c"
  fit: "626cbd81b7693810"
  nsga2: "8fbb52a5282a3a46"
