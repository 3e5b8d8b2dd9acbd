# Bad input: a stray ',' where the document's first value should start (yaml-cpp 0.7's
# LoadAll never returns on it; found by fuzz/fuzz_scenario_config).
,kind: settle
materials: clay_study
time:
  duration_s: 0.1
