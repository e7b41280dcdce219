# io/: readers, writers and pictures. Data beside the tests: xml/ (pattern XML corpus, bad/ with
# the exact messages and good/), csv/bad (recordings corpus, expected.txt), sheet/ (FOLD and
# SVG corpus bad/, square.xml).

# Pattern XML (io/pattern_xml.c): bad corpus with exact messages, SI values, round trips,
# size limit, allocation-failure injection. Label "io".
add_executable(test_pattern_xml test_pattern_xml.c)
target_compile_options(test_pattern_xml PRIVATE ${MF_C_WARNINGS})
target_link_libraries(test_pattern_xml PRIVATE magfold_lib)
add_test(NAME io.pattern_xml
         COMMAND test_pattern_xml ${CMAKE_CURRENT_SOURCE_DIR}/xml ${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/xml)
set_tests_properties(io.pattern_xml PROPERTIES LABELS io TIMEOUT 300)

# recordings CSV (io/csv.c), atomic output (io/atomic.c), plots (io/plot.c), label "io"
foreach(t test_csv test_plot)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE magfold_lib)
  target_compile_options(${t} PRIVATE ${MF_C_WARNINGS})
endforeach()
add_test(NAME io.csv COMMAND test_csv ${CMAKE_CURRENT_SOURCE_DIR}/csv/bad ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME io.plot COMMAND test_plot ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.csv io.plot PROPERTIES LABELS io)
# pictures: one magnetization colour rule and key in every picture, what acts drawn (PNGs left to look at)
add_executable(test_pictures test_pictures.c)
target_link_libraries(test_pictures PRIVATE magfold_lib)
target_compile_options(test_pictures PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_pictures PRIVATE ${PROJECT_SOURCE_DIR}/io ${PROJECT_SOURCE_DIR}/engine)
add_test(NAME io.pictures COMMAND test_pictures ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.pictures PROPERTIES LABELS io)

# comparison panels (io/plot_panels.c) and the JSON report writer (io/json.c), label "io"
foreach(t test_json test_panels)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE magfold_lib)
  target_compile_options(${t} PRIVATE ${MF_C_WARNINGS})
endforeach()
add_test(NAME io.panels.json COMMAND test_json ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME io.panels.plot COMMAND test_panels ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(io.panels.json io.panels.plot PROPERTIES LABELS io)

# Sheet formats and geometry (io/sheet_formats.c, fold.c, svg_import.c; pattern/sheet_geom.c,
# sheet_lint.c): XML/FOLD/SVG round trips, arrangements, lints. Label "sheet".
add_executable(test_sheetio test_sheetio.c)
target_compile_options(test_sheetio PRIVATE ${MF_C_WARNINGS})
target_link_libraries(test_sheetio PRIVATE magfold_lib)
add_test(NAME sheet.io COMMAND test_sheetio ${CMAKE_CURRENT_SOURCE_DIR}/sheet ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sheet.io PROPERTIES LABELS sheet TIMEOUT 120)
add_executable(test_formats test_formats.c)
target_compile_options(test_formats PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_formats PRIVATE ${CMAKE_SOURCE_DIR}/io)
target_link_libraries(test_formats PRIVATE magfold_lib)
add_test(NAME sheet.formats COMMAND test_formats ${CMAKE_CURRENT_SOURCE_DIR}/sheet ${CMAKE_CURRENT_BINARY_DIR}
         ${CMAKE_SOURCE_DIR}/patterns WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/sheet)
# magfold convert / info / check end to end on the shipped Miura crease pattern
add_test(NAME sheet.convert COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/e2e_convert.sh $<TARGET_FILE:magfold>
         ${CMAKE_CURRENT_SOURCE_DIR}/sheet ${CMAKE_SOURCE_DIR}/patterns ${CMAKE_CURRENT_BINARY_DIR}/convert)
set_tests_properties(sheet.formats sheet.convert PROPERTIES LABELS sheet TIMEOUT 120)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# crease patterns drawn by others (sheet/cp, PROVENANCE.md) against an independent Python reader
# (cp_ref.py): the tolerance model, crossings, opacity targets, CSS colours, messages
add_test(NAME sheet.cp_real COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cp_real.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-cp-real)
set_tests_properties(sheet.cp_real PROPERTIES LABELS "sheet;e2e" TIMEOUT 300)
# every SVG of sheet/cp: read as cp_ref.py reads it, or refused in one line for a listed reason
add_test(NAME sheet.cp_corpus COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cp_real.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-cp-corpus --corpus)
set_tests_properties(sheet.cp_corpus PROPERTIES LABELS "sheet;e2e;slow" TIMEOUT 900)
# reading SVG is n log n: a 100,800-segment grid in under 10 s, counts by hand on generated grids
add_test(NAME sheet.svg_flatten COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_svg_flatten.py
         $<TARGET_FILE:magfold> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-svg-flatten)
set_tests_properties(sheet.svg_flatten PROPERTIES LABELS "sheet;e2e" TIMEOUT 300)
add_test(NAME sheet.svg_scale COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_svg_scale.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-svg-scale)
set_tests_properties(sheet.svg_scale PROPERTIES LABELS "sheet;e2e" TIMEOUT 300)
# its absolute time bound is the release build's (a sanitized Debug build reads the 100k grid in
# ~23 s): under the sanitizers only the growth with size is checked
if(MF_SANITIZE)
  set_tests_properties(sheet.svg_scale PROPERTIES ENVIRONMENT "MF_TEST_SANITIZED=1")
endif()
# convert --add-patches: every M/V crease of six corpus files folds with its label's sign
add_test(NAME sheet.add_patches COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_add_patches.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-add-patches)
set_tests_properties(sheet.add_patches PROPERTIES LABELS "sheet;e2e" TIMEOUT 300)

# 3D FE pictures (io/solid_plot.c): a short clamped rod straight and bent, PNG and SVG, the marks,
# the rod's pixels read back (PNGs left to look at), label "io"
add_executable(test_solid_plot test_solid_plot.c)
target_link_libraries(test_solid_plot PRIVATE magfold_lib)
target_compile_options(test_solid_plot PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_solid_plot PRIVATE ${PROJECT_SOURCE_DIR}/io ${PROJECT_SOURCE_DIR}/engine)
add_test(NAME io.solid_plot COMMAND test_solid_plot ${CMAKE_CURRENT_BINARY_DIR} strip)
set_tests_properties(io.solid_plot PROPERTIES LABELS "io;fe")
# the same for a sheet in 18-node wedges (a flap meshed by gmsh, folded by hand): the surface drawn
# against the mesh's "surface" group, the VTU (type 32) read back, the patch's pixels
add_test(NAME io.solid_plot_sheet COMMAND test_solid_plot ${CMAKE_CURRENT_BINARY_DIR} sheet)
set_tests_properties(io.solid_plot_sheet PROPERTIES LABELS "io;fe;mesh")
add_test(NAME io.solid_plot_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/e2e_solid_plot.sh $<TARGET_FILE:magfold>
         ${CMAKE_CURRENT_BINARY_DIR}/solid_cli)
set_tests_properties(io.solid_plot_cli PROPERTIES LABELS "io;fe;cli" TIMEOUT 120)
# the 3D viewer page (simulate --html) in headless chromium (software WebGL): it loads without
# errors, draws the sheet's and the strips' mountain and valley colours, #step=last draws another
# picture; skipped without chromium (scripts/packages-viewer.txt)
add_test(NAME io.viewer COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer.py
         $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-viewer)
set_tests_properties(io.viewer PROPERTIES LABELS "io;e2e" TIMEOUT 180 SKIP_RETURN_CODE 77)
