# pattern/: the sheet container (sheet.c), geometry, meshing and mesh I/O (label "mesh").
add_executable(test_sheet test_sheet.c)
target_link_libraries(test_sheet PRIVATE magfold_lib)
add_test(NAME unit.sheet COMMAND test_sheet)
set_tests_properties(unit.sheet PROPERTIES LABELS "unit")

add_executable(test_mesh test_mesh.c)
target_link_libraries(test_mesh PRIVATE magfold_lib ${GMSH_LIBRARY})  # it also opens files with gmsh itself
target_compile_options(test_mesh PRIVATE ${MF_C_WARNINGS})
add_test(NAME mesh.unit COMMAND test_mesh ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
# the verb end to end: outputs, exit 2 with one FILE:LINE line on bad input, inputs never overwritten
add_test(NAME mesh.cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mesh_cli.sh $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mesh.unit mesh.cli PROPERTIES LABELS mesh)

# the effect catalog: entries, the one parser, the schema, bounds refused alike by every engine
add_executable(test_catalog test_catalog.c)
target_link_libraries(test_catalog PRIVATE magfold_lib)
target_compile_definitions(test_catalog PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.catalog COMMAND test_catalog)
set_tests_properties(unit.catalog PROPERTIES LABELS "unit")

# 3D meshes of strips (pattern/mesh3d.c): volumes, areas, midside nodes, conformity, refusals
add_executable(test_mesh3d test_mesh3d.c)
target_link_libraries(test_mesh3d PRIVATE magfold_lib)
target_include_directories(test_mesh3d PRIVATE ${CMAKE_SOURCE_DIR}/io)
add_test(NAME mesh.mesh3d COMMAND test_mesh3d ${CMAKE_SOURCE_DIR})
set_tests_properties(mesh.mesh3d PROPERTIES LABELS "mesh;validation")

# An air box around a 3D strip mesh (mf_mesh3d_options.air): volumes, conformity with the air, box faces, sizes, no change without air
add_executable(test_mesh3d_air test_mesh3d_air.c)
target_link_libraries(test_mesh3d_air PRIVATE magfold_lib)
target_include_directories(test_mesh3d_air PRIVATE ${CMAKE_SOURCE_DIR}/io)
target_compile_options(test_mesh3d_air PRIVATE ${MF_C_WARNINGS})
add_test(NAME mesh.mesh3d_air COMMAND test_mesh3d_air ${CMAKE_SOURCE_DIR})
set_tests_properties(mesh.mesh3d_air PROPERTIES LABELS "mesh;validation")

# 3D meshes of sheets (pattern/mesh3d_sheet.c): region volumes, crease slab, conformity and bonds, layers, Miura
add_executable(test_mesh3d_sheet test_mesh3d_sheet.c)
target_link_libraries(test_mesh3d_sheet PRIVATE magfold_lib)
target_include_directories(test_mesh3d_sheet PRIVATE ${CMAKE_SOURCE_DIR}/io)
target_compile_options(test_mesh3d_sheet PRIVATE ${MF_C_WARNINGS})
add_test(NAME mesh.mesh3d_sheet COMMAND test_mesh3d_sheet ${CMAKE_SOURCE_DIR})
set_tests_properties(mesh.mesh3d_sheet PROPERTIES LABELS "mesh;validation")
