# The MEK (engine/mek*.c): single hinge, symmetries, derivatives vs finite differences, closed
# chains, the hard-magnetic elastica table, buckling, allocation failures.
add_executable(test_mek test_mek.c)
target_link_libraries(test_mek PRIVATE magfold_lib)
target_include_directories(test_mek PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_definitions(test_mek PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.mek COMMAND test_mek)
set_tests_properties(unit.mek PROPERTIES LABELS "unit;validation;data")

# arc-length continuation of a snapping strip (the MEK through engine/continuation.c) against the
# MEK's own energy landscape
add_executable(test_mek_arc test_mek_arc.c)
target_link_libraries(test_mek_arc PRIVATE magfold_lib)
add_test(NAME unit.mek_arc COMMAND test_mek_arc)
set_tests_properties(unit.mek_arc PROPERTIES LABELS "unit;validation")

# the MEK against a pure-Python reimplementation (validation.mek_ref.*, validation.mek_vs_ref.*)
add_subdirectory(independent)
