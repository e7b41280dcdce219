# Diagnosis (engine/diagnose.c). On concealed data: 32 effect cases and 8 controls drawn from a
# fixed seed (suite.py); on a sheet: an effect located at the right crease (test_sheet_diagnose.c).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME diagnosis.suite
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/suite.py $<TARGET_FILE:magfold>
          ${CMAKE_CURRENT_BINARY_DIR}/suite --table ${CMAKE_CURRENT_BINARY_DIR}/suite-table.md)
set_tests_properties(diagnosis.suite PROPERTIES LABELS "validation;slow" TIMEOUT 900)
# Several effects, physics outside the catalog, controls: 36 cases from another fixed seed
# (suite_multi.py); the issue's four goals are its exit status (docs/diagnosis.md).
add_test(NAME diagnosis.suite_multi
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/suite_multi.py $<TARGET_FILE:magfold>
          ${CMAKE_CURRENT_BINARY_DIR}/suite_multi --table ${CMAKE_CURRENT_BINARY_DIR}/suite-multi-table.md)
set_tests_properties(diagnosis.suite_multi PROPERTIES LABELS "validation;slow" TIMEOUT 2400)
add_executable(test_sheet_diagnose test_sheet_diagnose.c)
target_link_libraries(test_sheet_diagnose PRIVATE magfold_lib)
add_test(NAME sheet.diagnose COMMAND test_sheet_diagnose ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.diagnose PROPERTIES LABELS "sheet;validation")
# Honest verdicts (honest.py): two concealed effects named together; FE-made recordings
# diagnosed with the MEK (model-form flag, no sample defect); a field 10 deg off (unexplained);
# an FE diagnosis on a coarse mesh (the discretisation-error guard).
foreach(case two fe-made field mesh)
  string(REPLACE "-" "_" tname ${case})
  add_test(NAME diagnosis.honest.${tname}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/honest.py $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/honest-${case} --only ${case})
  set_tests_properties(diagnosis.honest.${tname} PROPERTIES LABELS "validation" TIMEOUT 600)
endforeach()
# the two that run FE models (65 s and 21 s in a release build) are left out of the sanitizer stage
set_tests_properties(diagnosis.honest.fe_made diagnosis.honest.mesh PROPERTIES LABELS "validation;slow")
