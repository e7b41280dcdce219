# Sheet formats and geometry (issue 8): XML/FOLD/SVG round trips, arrangements, lints. Label "sheet".
add_executable(test_sheetio test_sheetio.c)
target_compile_options(test_sheetio PRIVATE ${MF_C_WARNINGS})
target_link_libraries(test_sheetio PRIVATE magfold_lib)
add_test(NAME sheet.io COMMAND test_sheetio ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sheet.io PROPERTIES LABELS sheet TIMEOUT 120)
