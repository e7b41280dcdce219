# The command line as a newcomer meets it: help on every verb, specific messages for bad
# option values, outputs checked before computing, and the small things (plurals, -0, paths).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli.help COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_help.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-help)
add_test(NAME cli.outputs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_outputs.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-outputs)
add_test(NAME cli.small COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_small.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-small)
add_test(NAME cli.progress COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-progress)
set_tests_properties(cli.help cli.outputs cli.small cli.progress PROPERTIES LABELS "e2e;cli")
