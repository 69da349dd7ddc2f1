# Benchmarks (run by scripts/bench.sh, which prints the table).
add_executable(bench_pairs bench_pairs.cpp)
target_link_libraries(bench_pairs PRIVATE rpr_data)
rpr_apply_common(bench_pairs)
