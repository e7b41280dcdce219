# The sheet engine (engine/sheet/, bar and hinge): validation against closed forms (docs/sheet.md).
# Design and diagnosis on sheets are in tests/engine/design and tests/engine/diagnose.
add_executable(test_sheet_mech test_sheet_mech.c)
target_link_libraries(test_sheet_mech PRIVATE magfold_lib)
add_test(NAME sheet.mech COMMAND test_sheet_mech)
set_tests_properties(sheet.mech PROPERTIES LABELS "sheet")
add_executable(test_sheet_miura test_sheet_miura.c)
target_link_libraries(test_sheet_miura PRIVATE magfold_lib)
target_include_directories(test_sheet_miura PRIVATE ${CMAKE_SOURCE_DIR}/io)
add_test(NAME sheet.miura COMMAND test_sheet_miura ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sheet.miura PROPERTIES LABELS "sheet")
add_executable(test_sheet_accordion test_sheet_accordion.c)
target_link_libraries(test_sheet_accordion PRIVATE magfold_lib)
add_test(NAME sheet.accordion COMMAND test_sheet_accordion ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.accordion PROPERTIES LABELS "sheet")
# simulate on the shipped sheet patterns (needs the <sheet> reader)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME sheet.cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_sheet_cli.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(sheet.cli PROPERTIES LABELS "sheet;e2e")
# pseudo-arc-length continuation: snap-through of a fold (data/snap-fold.xml) against its closed form, a Miura sheet
add_executable(test_sheet_arc test_sheet_arc.c)
target_link_libraries(test_sheet_arc PRIVATE magfold_lib)
target_include_directories(test_sheet_arc PRIVATE ${CMAKE_SOURCE_DIR}/io)
add_test(NAME sheet.arc COMMAND test_sheet_arc ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.arc PROPERTIES LABELS "sheet;validation")
# every allocation of a sheet sweep made to fail in turn: MF_ERR_MEMORY, never a solver failure
add_executable(test_sheet_alloc test_sheet_alloc.c)
target_link_libraries(test_sheet_alloc PRIVATE magfold_lib)
add_test(NAME sheet.alloc COMMAND test_sheet_alloc ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.alloc PROPERTIES LABELS "sheet;unit")
# a patch's couple and weight over its footprint: triangulation independence, the torque by hand, derivatives
add_executable(test_sheet_couple test_sheet_couple.c)
target_link_libraries(test_sheet_couple PRIVATE magfold_lib)
target_include_directories(test_sheet_couple PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
add_test(NAME sheet.couple COMMAND test_sheet_couple)
set_tests_properties(sheet.couple PROPERTIES LABELS "sheet;validation")

# contact between faces: the barrier's derivatives, a crease stopped at the thickness-limited angle,
# a Z-fold stacked without interpenetration (an independent triangle-triangle distance), the cost
add_executable(test_sheet_contact test_sheet_contact.c)
target_link_libraries(test_sheet_contact PRIVATE magfold_lib)
target_include_directories(test_sheet_contact PRIVATE ${CMAKE_SOURCE_DIR}/tests/common ${CMAKE_SOURCE_DIR}/io)
add_test(NAME sheet.contact COMMAND test_sheet_contact ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.contact PROPERTIES LABELS "sheet;validation")
if(MF_SANITIZE)
  set_tests_properties(sheet.contact PROPERTIES ENVIRONMENT "MF_TEST_SANITIZED=1")
endif()

# the section stiffness (panel and fold hinges) against plate theory: pure twist, Saint-Venant, cylindrical bending
add_executable(test_sheet_plate test_sheet_plate.c)
target_link_libraries(test_sheet_plate PRIVATE magfold_lib)
add_test(NAME sheet.plate COMMAND test_sheet_plate)
set_tests_properties(sheet.plate PROPERTIES LABELS "sheet;validation")

# rigid-origami closed forms at the defaults (shipped Miura, a general flat-foldable degree-4 vertex, a single
# crease) with the error's fall as panels and bars are stiffened (magnets not scaled)
add_executable(test_sheet_closed test_sheet_closed.c)
target_link_libraries(test_sheet_closed PRIVATE magfold_lib)
target_include_directories(test_sheet_closed PRIVATE ${CMAKE_SOURCE_DIR}/tests/common ${CMAKE_SOURCE_DIR}/io)
add_test(NAME sheet.closed COMMAND test_sheet_closed ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.closed PROPERTIES LABELS "sheet;validation")
# the public crease-spring accessors (stiffness, rest angle) against patterns/flap-sheet.xml's closed form
add_executable(test_sheet_crease_spring test_sheet_crease_spring.c)
target_link_libraries(test_sheet_crease_spring PRIVATE magfold_lib)
add_test(NAME sheet.crease_spring COMMAND test_sheet_crease_spring ${CMAKE_SOURCE_DIR})
set_tests_properties(sheet.crease_spring PROPERTIES LABELS "sheet;unit")
