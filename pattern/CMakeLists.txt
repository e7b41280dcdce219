target_sources(magfold_lib PRIVATE pattern.c)
# geometry kernel (CGAL, one C++ translation unit) and meshing (gmsh C API): issue 5
find_package(CGAL REQUIRED)
find_path(GMSH_INCLUDE_DIR gmshc.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/geom_cgal.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mesh.c)
target_include_directories(magfold_lib SYSTEM PUBLIC ${GMSH_INCLUDE_DIR})
target_link_libraries(magfold_lib PUBLIC CGAL::CGAL ${GMSH_LIBRARY})
