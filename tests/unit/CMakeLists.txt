add_executable(test_mek test_mek.c)
target_link_libraries(test_mek PRIVATE magfold_lib)
target_include_directories(test_mek PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_definitions(test_mek PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.mek COMMAND test_mek)
set_tests_properties(unit.mek PROPERTIES LABELS "unit;validation;data")

add_executable(test_sheet test_sheet.c)
target_link_libraries(test_sheet PRIVATE magfold_lib)
add_test(NAME unit.sheet COMMAND test_sheet)
set_tests_properties(unit.sheet PROPERTIES LABELS "unit")

# the effect catalog: entries, the one parser, the schema, bounds refused alike by every engine
add_executable(test_catalog test_catalog.c)
target_link_libraries(test_catalog PRIVATE magfold_lib)
target_compile_definitions(test_catalog PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.catalog COMMAND test_catalog)
set_tests_properties(unit.catalog PROPERTIES LABELS "unit;data")

# a fourth engine registered through the ops table from this test alone
add_executable(test_engine_plugin test_engine_plugin.c)
target_link_libraries(test_engine_plugin PRIVATE magfold_lib)
target_include_directories(test_engine_plugin PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_definitions(test_engine_plugin PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.engine_plugin COMMAND test_engine_plugin)
set_tests_properties(unit.engine_plugin PROPERTIES LABELS "unit;validation;data")

# arc-length continuation of a snapping strip (the MEK through engine/continuation.c) against the
# MEK's own energy landscape
add_executable(test_mek_arc test_mek_arc.c)
target_link_libraries(test_mek_arc PRIVATE magfold_lib)
add_test(NAME unit.mek_arc COMMAND test_mek_arc)
set_tests_properties(unit.mek_arc PROPERTIES LABELS "unit;validation")

add_executable(test_sparse test_sparse.c)
target_link_libraries(test_sparse PRIVATE magfold_lib)
target_include_directories(test_sparse PRIVATE ${CMAKE_SOURCE_DIR}/engine)
add_test(NAME unit.sparse COMMAND test_sparse)
set_tests_properties(unit.sparse PROPERTIES LABELS "unit")
