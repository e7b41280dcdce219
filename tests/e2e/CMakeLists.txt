find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME e2e.cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(e2e.cli PROPERTIES LABELS "e2e;data")
# an SVG Miura + patches in the XML folds; FOLD frames and VTU read back
add_test(NAME e2e.miura_svg COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_miura_svg.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-miura)
set_tests_properties(e2e.miura_svg PROPERTIES LABELS "e2e;sheet")
add_test(NAME e2e.recordings COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_recordings.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-recordings)
set_tests_properties(e2e.recordings PROPERTIES LABELS e2e)
# the FE stability column, --at naming the fields drawn, the table's note on crease columns
add_test(NAME e2e.pictures COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_pictures_cli.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-pictures)
set_tests_properties(e2e.pictures PROPERTIES LABELS e2e)
# the README's tour, run and compared line by line (slow: it runs the FE and MSS examples)
add_test(NAME e2e.readme COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_readme.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-readme)
set_tests_properties(e2e.readme PROPERTIES LABELS "e2e;slow" TIMEOUT 1800)
# simulate --arc-length on a strip: patterns/snap-strip.xml through its two limit points, against
# the strip's equilibrium curve written from the model statement
add_test(NAME e2e.arc_strip COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_arc_strip.py $<TARGET_FILE:magfold>
         ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-arc-strip)
set_tests_properties(e2e.arc_strip PROPERTIES LABELS e2e)
# thickness per region: formats, bad values, a one-crease SVG and the shipped Miura fold with flat panels, check's ratio
add_test(NAME e2e.thickness COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_thickness.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-thickness)
set_tests_properties(e2e.thickness PROPERTIES LABELS "e2e;sheet")
# simulate --mesh-error against the finer sweep run by hand (2D, 3D, 2D Maxwell stress)
add_test(NAME e2e.mesh_error COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_error.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-mesh-error)
set_tests_properties(e2e.mesh_error PROPERTIES LABELS "e2e;fe" TIMEOUT 300)
