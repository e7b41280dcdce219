target_sources(magfold_lib PRIVATE pattern.c effect_catalog.c sheet.c sheet_geom.c sheet_lint.c pt_grid.c)
# geometry kernel (CGAL, one C++ translation unit) and meshing (gmsh C API)
find_package(CGAL REQUIRED)
find_path(GMSH_INCLUDE_DIR gmshc.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/geom_cgal.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mesh.c
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_isolate.c   ${CMAKE_CURRENT_SOURCE_DIR}/gmsh_dl.c
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh3d.c ${CMAKE_CURRENT_SOURCE_DIR}/mesh3d_sheet.c ${CMAKE_CURRENT_SOURCE_DIR}/mesh3d_magnet.c)
# gmsh is loaded on first use (gmsh_dl.h), by its soname: nothing links it
execute_process(COMMAND objdump -p ${GMSH_LIBRARY} OUTPUT_VARIABLE MF_GMSH_DYNAMIC ERROR_QUIET)
string(REGEX MATCH "SONAME +([^ \n]+)" _ "${MF_GMSH_DYNAMIC}")
set(MF_GMSH_SONAME "${CMAKE_MATCH_1}")
if(NOT MF_GMSH_SONAME)
  get_filename_component(MF_GMSH_SONAME ${GMSH_LIBRARY} REALPATH)
endif()
message(STATUS "gmsh: loaded on first use as ${MF_GMSH_SONAME}")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/gmsh_dl.c TARGET_DIRECTORY magfold_lib PROPERTIES
  COMPILE_DEFINITIONS "MF_GMSH_SONAME=\"${MF_GMSH_SONAME}\"")
target_include_directories(magfold_lib SYSTEM PUBLIC ${GMSH_INCLUDE_DIR})
target_link_libraries(magfold_lib PUBLIC CGAL::CGAL ${CMAKE_DL_LIBS})
# GCC reports a false -Wmaybe-uninitialized inside CGAL's Epic_converter (inlined from the
# system headers) when the sanitizers are on; and UBSan's vptr check flags the static
# downcasts CGAL's arrangement DCEL makes by design (Arrangement_2_iterators.h). Both are
# CGAL's code, not ours: silence them for this one translation unit only.
set(MF_GEOM_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(MF_SANITIZE)
  list(APPEND MF_GEOM_OPTIONS -fno-sanitize=vptr)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/geom_cgal.cpp TARGET_DIRECTORY magfold_lib PROPERTIES
  COMPILE_OPTIONS "${MF_GEOM_OPTIONS}")
