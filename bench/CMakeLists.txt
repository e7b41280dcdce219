# Benchmarks: built with the project, run by hand (`build/bench/bench_mek`).
add_executable(bench_mek bench_mek.c)
target_link_libraries(bench_mek PRIVATE magfold_lib)
target_include_directories(bench_mek PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_compile_options(bench_mek PRIVATE ${MF_C_WARNINGS})
