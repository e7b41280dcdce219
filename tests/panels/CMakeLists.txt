# io tests: comparison panels and the JSON report writer (label "io").
foreach(t test_json test_panels)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE magfold_lib)
  target_compile_options(${t} PRIVATE ${MF_C_WARNINGS})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()
add_test(NAME io.panels.json COMMAND test_json ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME io.panels.plot COMMAND test_panels ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.panels.json io.panels.plot PROPERTIES LABELS io)
set_tests_properties(io.panels.plot PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
