# benchmarks read engine internals (statistics, kernels): white-box like the tests
add_compile_definitions(MF_WHITEBOX)
# Benchmarks: built with the project, run by hand (`build/bench/bench_mek`).
add_executable(bench_mek bench_mek.c)
target_link_libraries(bench_mek PRIVATE magfold_lib)
target_include_directories(bench_mek PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_options(bench_mek PRIVATE ${MF_C_WARNINGS})
# meshing of the paper's three structures at Table 3 densities
add_executable(bench_mesh bench_mesh.c)
target_link_libraries(bench_mesh PRIVATE magfold_lib)
target_compile_options(bench_mesh PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(bench_mesh PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_diagnose bench_diagnose.c)
target_link_libraries(bench_diagnose PRIVATE magfold_lib)
target_include_directories(bench_diagnose PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_options(bench_diagnose PRIVATE ${MF_C_WARNINGS})
# design optimizer
add_executable(bench_design bench_design.c)
target_link_libraries(bench_design PRIVATE magfold_lib)
target_compile_options(bench_design PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(bench_design PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# FE engine: Newton iteration split, accordion sweep
add_executable(bench_fe bench_fe.c)
target_link_libraries(bench_fe PRIVATE magfold_lib)
target_include_directories(bench_fe PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(bench_fe PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(bench_fe PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# sheet engine: 20 x 20 Miura sweep
add_executable(bench_sheet bench_sheet.c)
target_link_libraries(bench_sheet PRIVATE magfold_lib)
target_include_directories(bench_sheet PRIVATE ${CMAKE_SOURCE_DIR}/engine ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_options(bench_sheet PRIVATE ${MF_C_WARNINGS})
# Maxwell surface stress: the paper's structures, box study, field share
add_executable(bench_mss bench_mss.c)
target_link_libraries(bench_mss PRIVATE magfold_lib)
target_include_directories(bench_mss PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(bench_mss PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(bench_mss PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# 3D FE engine: the fe3d.rod sweep, LDL^T vs supernodal LL^T, one Newton iteration at ~50k-500k DoFs
add_executable(bench_fe3d bench_fe3d.c)
target_link_libraries(bench_fe3d PRIVATE magfold_lib)
target_include_directories(bench_fe3d PRIVATE ${CMAKE_SOURCE_DIR}/engine ${CMAKE_SOURCE_DIR}/tests/common)
target_compile_options(bench_fe3d PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(bench_fe3d PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
