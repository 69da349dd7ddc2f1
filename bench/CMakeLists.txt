# Benchmarks (run by scripts/bench.sh, which prints the table).
add_executable(bench_pairs bench_pairs.cpp)
target_link_libraries(bench_pairs PRIVATE rpr_data)
rpr_apply_common(bench_pairs)
add_executable(bench_retrieval bench_retrieval.cpp)
target_link_libraries(bench_retrieval PRIVATE rpr_eval)
rpr_apply_common(bench_retrieval)
