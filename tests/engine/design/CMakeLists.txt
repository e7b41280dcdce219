# Design optimizer (engine/design.c, design_sheet.c): engine tests and the command line end to
# end, on strips (design.*) and on sheets (sheet.design_*, data/design-flaps.xml).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_executable(test_design test_design.c)
target_link_libraries(test_design PRIVATE magfold_lib)
target_compile_options(test_design PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_design PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME design.engine COMMAND test_design)
set_tests_properties(design.engine PROPERTIES LABELS "design;validation")
add_test(NAME design.cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_design_cli.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(design.cli PROPERTIES LABELS "design;e2e")
# design on sheets: IFT sensitivities vs re-solved equilibria, a design run (docs/sheet.md)
add_executable(test_sheet_design test_sheet_design.c)
target_link_libraries(test_sheet_design PRIVATE magfold_lib)
target_compile_options(test_sheet_design PRIVATE ${MF_C_WARNINGS})
add_test(NAME sheet.design_sens COMMAND test_sheet_design ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.design_sens PROPERTIES LABELS "sheet;validation;design")
add_test(NAME sheet.design_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_sheet_design_cli.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/design-cli)
set_tests_properties(sheet.design_cli PROPERTIES LABELS "sheet;design;e2e")
