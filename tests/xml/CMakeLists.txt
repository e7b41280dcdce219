# Pattern XML (io/pattern_xml.c): bad corpus with exact messages, SI values, round trips,
# size limit, allocation-failure injection. Label "io".
add_executable(test_pattern_xml test_pattern_xml.c)
target_compile_options(test_pattern_xml PRIVATE ${MF_C_WARNINGS})
target_link_libraries(test_pattern_xml PRIVATE magfold_lib)
add_test(NAME io.pattern_xml
         COMMAND test_pattern_xml ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(io.pattern_xml PROPERTIES LABELS io TIMEOUT 300)
