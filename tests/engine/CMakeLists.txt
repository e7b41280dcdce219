# Engine tests, one folder per part of engine/: mek (and its independent reimplementation),
# fe (and fe/mss), sheet, fit, design, diagnose.
add_subdirectory(mek)
add_subdirectory(fe)
add_subdirectory(fe3d)
add_subdirectory(sheet)
add_subdirectory(fit)
add_subdirectory(design)
add_subdirectory(diagnose)

# the one sparse kernel (engine/sparse.c) against closed forms and Sylvester's inertia
add_executable(test_sparse test_sparse.c)
target_link_libraries(test_sparse PRIVATE magfold_lib)
target_include_directories(test_sparse PRIVATE ${CMAKE_SOURCE_DIR}/engine)
add_test(NAME unit.sparse COMMAND test_sparse)
set_tests_properties(unit.sparse PROPERTIES LABELS "unit")

# a fourth engine registered through the ops table from this test alone
add_executable(test_engine_plugin test_engine_plugin.c)
target_link_libraries(test_engine_plugin PRIVATE magfold_lib)
target_include_directories(test_engine_plugin PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_definitions(test_engine_plugin PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.engine_plugin COMMAND test_engine_plugin)
set_tests_properties(unit.engine_plugin PROPERTIES LABELS "unit;validation")

# the continuation driver's field sweep (engine/cont_sweep.c) against the roots of a cubic
add_executable(test_cont_sweep test_cont_sweep.c)
target_link_libraries(test_cont_sweep PRIVATE magfold_lib)
target_include_directories(test_cont_sweep PRIVATE ${CMAKE_SOURCE_DIR}/engine)
add_test(NAME unit.cont_sweep COMMAND test_cont_sweep)
set_tests_properties(unit.cont_sweep PROPERTIES LABELS "unit")

# the staggered schemes' quasi-Newton (engine/iqn.c) on affine fixed points with known answers
add_executable(test_iqn test_iqn.c)
target_link_libraries(test_iqn PRIVATE magfold_lib)
target_include_directories(test_iqn PRIVATE ${CMAKE_SOURCE_DIR}/engine)
add_test(NAME unit.iqn COMMAND test_iqn)
set_tests_properties(unit.iqn PROPERTIES LABELS "unit")
