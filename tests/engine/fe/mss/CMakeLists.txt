# Magnetostatics and Maxwell surface stress tests. Labels: mss, unit, validation, slow.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_executable(test_mss test_mss.c)
target_link_libraries(test_mss PRIVATE magfold_lib)
target_include_directories(test_mss PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_mss PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_mss PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME mss.uniform COMMAND test_mss uniform ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.uniform PROPERTIES LABELS "mss;unit")
add_test(NAME mss.rect COMMAND test_mss rect ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.rect PROPERTIES LABELS "mss;validation")
add_test(NAME mss.torque COMMAND test_mss torque ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.torque PROPERTIES LABELS "mss;validation")
add_test(NAME mss.adjoint COMMAND test_mss adjoint ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.adjoint PROPERTIES LABELS "mss;unit")
add_test(NAME mss.cantilever COMMAND test_mss cantilever ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.cantilever PROPERTIES LABELS "mss;validation")
# the command line end to end: field lines, tractions and the reaction force of the two-segment accordion
add_test(NAME mss.cli COMMAND magfold simulate ${CMAKE_SOURCE_DIR}/patterns/accordion2.xml --engine fe --method mss
         --field 0:45:15 --at 0,45 --plot ${CMAKE_CURRENT_BINARY_DIR}/mss_accordion2.png --vtu ${CMAKE_CURRENT_BINARY_DIR}/mss_vtu)
set_tests_properties(mss.cli PROPERTIES LABELS "mss;e2e" PASS_REGULAR_EXPRESSION "MSS: self-field 1;.*field.pvd.*wrote [^ ]*mss_accordion2.png")
add_test(NAME mss.reaction COMMAND test_mss reaction ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.reaction PROPERTIES LABELS "mss;validation")
add_test(NAME mss.boxsize COMMAND test_mss boxsize ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.boxsize PROPERTIES LABELS "mss;validation")
# the thin rod (patterns/zhao2019-rod.xml): the MSS default mesh's layers, its tip within 1 % of
# 16 layers computed here, Newton's third law, symmetry (~65 s CPU)
add_test(NAME mss.thinrod COMMAND test_mss thinrod ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.thinrod PROPERTIES LABELS "mss;validation;slow" TIMEOUT 600)
add_test(NAME mss.resolve COMMAND test_mss resolve ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.resolve PROPERTIES LABELS "mss;unit")
add_test(NAME mss.state COMMAND test_mss state ${CMAKE_SOURCE_DIR})
set_tests_properties(mss.state PROPERTIES LABELS "mss;unit")
# diagnose --engine fe --method mss tells self-field from gravity (two synthesized
# recordings of accordion4, coarse mesh; ~2-4 min Release: slow, skipped by the sanitizer pass)
add_test(NAME mss.diagnose COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_mss_diagnose.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/diagnose)
set_tests_properties(mss.diagnose PROPERTIES LABELS "mss;validation;slow" TIMEOUT 900 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
# a recording made by the MSS at the default mesh, diagnosed on the coarse one: unexplained,
# never gravity (the coarse mesh's error is not a sample's physics; ~2 min Release)
add_test(NAME mss.diagnose_default COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_mss_diagnose_default.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/diagnose_default)
set_tests_properties(mss.diagnose_default PROPERTIES LABELS "mss;validation;slow" TIMEOUT 900 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
