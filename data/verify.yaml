# hillwalk verify: the result hashes of the shipped reference cases (apps/cmd_verify.c says what
# each hash covers).  A change that is meant to change results updates them: run
# `hillwalk verify --print` and commit its output here, saying why in the commit message.
cases:
  walk: "e660c16182340db7 ca11a55201d5c0ae"
  fit: "626cbd81b7693810"
  nsga2: "8fbb52a5282a3a46"
