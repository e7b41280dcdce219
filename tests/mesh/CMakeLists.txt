# Geometry, meshing and mesh I/O (label "mesh").
add_executable(test_mesh test_mesh.c)
target_link_libraries(test_mesh PRIVATE magfold_lib ${GMSH_LIBRARY})  # it also opens files with gmsh itself
target_compile_options(test_mesh PRIVATE ${MF_C_WARNINGS})
target_include_directories(test_mesh PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
add_test(NAME mesh.unit COMMAND test_mesh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# the verb end to end: outputs, exit 2 with one FILE:LINE line on bad input, inputs never overwritten
add_test(NAME mesh.cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mesh.unit mesh.cli PROPERTIES LABELS mesh)
if(MF_SANITIZE)
  set_tests_properties(mesh.unit mesh.cli PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
