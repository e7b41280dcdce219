# Magnetostatics and Maxwell surface stress tests (issue 7). Labels: mss, unit, validation, slow.
add_executable(test_mss test_mss.c)
target_link_libraries(test_mss PRIVATE magfold_lib)
target_include_directories(test_mss PRIVATE ${CMAKE_SOURCE_DIR}/engine ${CMAKE_SOURCE_DIR}/tests/unit)
target_compile_options(test_mss PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_mss PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME mss.uniform COMMAND test_mss uniform ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.uniform PROPERTIES LABELS "mss;unit")
add_test(NAME mss.rect COMMAND test_mss rect ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.rect PROPERTIES LABELS "mss;validation")
add_test(NAME mss.torque COMMAND test_mss torque ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.torque PROPERTIES LABELS "mss;validation")
add_test(NAME mss.cantilever COMMAND test_mss cantilever ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.cantilever PROPERTIES LABELS "mss;validation")
# the issue's "done when": field lines, tractions and the reaction force of the two-segment accordion
add_test(NAME mss.cli COMMAND magfold simulate ${CMAKE_SOURCE_DIR}/patterns/accordion2.xml --engine fe --method mss
         --field 0:45:15 --at 0,45 --plot ${CMAKE_CURRENT_BINARY_DIR}/mss_accordion2.png --vtu ${CMAKE_CURRENT_BINARY_DIR}/mss_vtu)
set_tests_properties(mss.cli PROPERTIES LABELS "mss;e2e" PASS_REGULAR_EXPRESSION "MSS: self-field 1;.*field.pvd.*wrote [^ ]*mss_accordion2.png")
