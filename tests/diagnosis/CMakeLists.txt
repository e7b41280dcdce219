# Diagnosis on concealed data: 32 effect cases and 8 controls drawn from a fixed seed.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME diagnosis.suite
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/suite.py $<TARGET_FILE:magfold>
          ${CMAKE_CURRENT_BINARY_DIR}/suite --table ${CMAKE_CURRENT_BINARY_DIR}/suite-table.md)
set_tests_properties(diagnosis.suite PROPERTIES LABELS "validation;slow" TIMEOUT 900)
