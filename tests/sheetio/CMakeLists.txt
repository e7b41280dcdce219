# Sheet formats and geometry: XML/FOLD/SVG round trips, arrangements, lints. Label "sheet".
add_executable(test_sheetio test_sheetio.c)
target_compile_options(test_sheetio PRIVATE ${MF_C_WARNINGS})
target_link_libraries(test_sheetio PRIVATE magfold_lib)
add_test(NAME sheet.io COMMAND test_sheetio ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sheet.io PROPERTIES LABELS sheet TIMEOUT 120)
add_executable(test_formats test_formats.c)
target_compile_options(test_formats PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_formats PRIVATE ${CMAKE_SOURCE_DIR}/io)
target_link_libraries(test_formats PRIVATE magfold_lib)
add_test(NAME sheet.formats COMMAND test_formats ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_SOURCE_DIR}/patterns
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME sheet.convert COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/e2e_convert.sh $<TARGET_FILE:magfold>
         ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/patterns ${CMAKE_CURRENT_BINARY_DIR}/convert)
set_tests_properties(sheet.formats sheet.convert PROPERTIES LABELS sheet TIMEOUT 120)
