# Design optimizer: engine tests and the command line end to end.
add_executable(test_design test_design.c)
target_link_libraries(test_design PRIVATE magfold_lib)
target_include_directories(test_design PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_compile_options(test_design PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_design PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME design.engine COMMAND test_design)
set_tests_properties(design.engine PROPERTIES LABELS "design;validation")
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME design.cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_design_cli.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(design.cli PROPERTIES LABELS "design;e2e")
# fontconfig's caches live until exit (cairo text in the before/after pictures)
set_tests_properties(design.engine design.cli PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
