# io tests: recordings CSV, atomic output, plots (label "io").
add_executable(test_csv test_csv.c)
target_link_libraries(test_csv PRIVATE magfold_lib)
target_compile_options(test_csv PRIVATE ${MF_C_WARNINGS})
add_test(NAME io.csv COMMAND test_csv ${CMAKE_CURRENT_SOURCE_DIR}/bad ${CMAKE_CURRENT_BINARY_DIR})

set_tests_properties(io.csv PROPERTIES LABELS io)
