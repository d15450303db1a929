# `meihua bench --only load`: the loader's figures are there, numbers, and plausible (a
# load takes memory and time). The goals (>= 30 MB/s, <= 10x) are for the report, never
# asserted: a shared machine's timings are not a test.
add_test(NAME cli.bench_load_section COMMAND bash -c "
  out=$($<TARGET_FILE:meihua> bench --only load --quick --json) || exit 1
  echo \"$out\"
  for key in load_file_mb load_mb_per_s load_wall_mb_per_s load_peak_memory_ratio save_mb_per_s; do
    echo \"$out\" | grep -Eq \"\\\"$key\\\": [0-9.e+]+,?$\" || { echo \"missing or not positive: $key\"; exit 1; }
  done")
set_tests_properties(cli.bench_load_section PROPERTIES ENVIRONMENT "${MEIHUA_CLI_ENV}" TIMEOUT 300)
