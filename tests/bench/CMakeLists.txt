# the measurement scripts of bench/ on inputs with known answers
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME bench.panel_modes COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_panel_modes.py
         ${CMAKE_SOURCE_DIR}/bench/fe3d_panel_modes.py ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(bench.panel_modes PROPERTIES LABELS "bench")
