# io tests: recordings CSV, atomic output, plots (label "io").
foreach(t test_csv test_plot)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE magfold_lib)
  target_compile_options(${t} PRIVATE ${MF_C_WARNINGS})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endforeach()
add_test(NAME io.csv COMMAND test_csv ${CMAKE_CURRENT_SOURCE_DIR}/bad ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME io.plot COMMAND test_plot ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.csv io.plot PROPERTIES LABELS io)
set_tests_properties(io.plot PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
# pictures: one magnetization colour rule and key in every picture, what acts drawn (PNGs left to look at)
add_executable(test_pictures test_pictures.c)
target_link_libraries(test_pictures PRIVATE magfold_lib)
target_compile_options(test_pictures PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_pictures PRIVATE ${PROJECT_SOURCE_DIR}/tests/common ${PROJECT_SOURCE_DIR}/tests/unit
  ${PROJECT_SOURCE_DIR}/io ${PROJECT_SOURCE_DIR}/engine)
add_test(NAME io.pictures COMMAND test_pictures ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.pictures PROPERTIES LABELS io ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
