target_sources(magfold_lib PRIVATE model.c mek.c mek_solve.c mek_shape.c effects.c fit.c diagnose.c diagnose_model.c linalg.c iqn.c result.c continuation.c cont_sweep.c mek_arc.c)
# FE engine: SuiteSparse CHOLMOD (+ OpenBLAS through it)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
target_sources(magfold_lib PRIVATE sparse.c)  # the sparse symmetric kernel (CHOLMOD) of the FE and sheet engines
target_sources(magfold_lib PRIVATE fe/fe_material.c fe/fe_assemble.c fe/fe_model.c fe/fe_solve.c fe/fe_output.c fe/fe_effects.c fe/fe_stability.c fe/fe_arc.c)
target_include_directories(magfold_lib SYSTEM PUBLIC ${CHOLMOD_INCLUDE_DIR}/..)
target_link_libraries(magfold_lib PUBLIC ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
# The single-threaded OpenBLAS (Debian's libopenblas0-serial) when it is there: the threaded
# one starts a pool of spinning threads when it is loaded, before main() can ask for one
# thread, and under a virtual-memory limit a worker retrying its buffer's mmap blocks the
# exit forever. Linked directly (so these sonames are loaded first and CHOLMOD's libblas.so.3
# and liblapack.so.3 resolve to them) with an RPATH that also covers their own dependency.
set(MF_OPENBLAS_SERIAL_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-serial")
if(EXISTS "${MF_OPENBLAS_SERIAL_DIR}/libopenblas.so.0")
  target_link_libraries(magfold_lib PUBLIC "${MF_OPENBLAS_SERIAL_DIR}/libopenblas.so.0"
    "${MF_OPENBLAS_SERIAL_DIR}/libblas.so.3" "${MF_OPENBLAS_SERIAL_DIR}/liblapack.so.3")
  target_link_options(magfold_lib PUBLIC "LINKER:--no-as-needed" "LINKER:--disable-new-dtags"
    "LINKER:-rpath,${MF_OPENBLAS_SERIAL_DIR}")
  message(STATUS "BLAS: single-threaded OpenBLAS from ${MF_OPENBLAS_SERIAL_DIR}")
else()
  message(WARNING "libopenblas0-serial not found: the BLAS CHOLMOD loads may start threads")
endif()
target_sources(magfold_lib PRIVATE design.c design_lm.c design_strip.c)  # inverse design: entry points, shared optimizer, strips
target_sources(magfold_lib PRIVATE design_sheet.c)  # inverse design on sheets
target_sources(magfold_lib PRIVATE fe/fe_magnetostatics.c fe/fe_mss.c)  # magnetostatics and MSS
# sheet engine: bar-and-hinge model, CHOLMOD
target_sources(magfold_lib PRIVATE sheet/bh_model.c sheet/bh_solve.c sheet/bh_arc.c sheet/bh_contact.c)
# 3D FE: the P2 tetrahedron and the 18-node wedge, the strip solver and its engine ops (engine/fe3d/, docs/fe3d.md)
target_sources(magfold_lib PRIVATE fe3d/fe3d_shape.c fe3d/fe3d_material.c fe3d/fe3d_element.c fe3d/fe3d_wedge.c
  fe3d/fe3d_model.c fe3d/fe3d_solve.c fe3d/fe3d_effects.c fe3d/fe3d_observe.c fe3d/fe3d_sheet.c fe3d/fe3d_ops.c fe3d/fe3d_mixed.c
  fe3d/fe3d_arc.c fe3d/fe3d_supports.c fe3d/fe3d_mag.c fe3d/fe3d_mag_motion.c fe3d/fe3d_mss.c)
