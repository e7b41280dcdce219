# The pattern schema is embedded in the library (generated at configure time; editing the
# schema re-runs the configure step).
set(MF_SCHEMA_RNG ${CMAKE_SOURCE_DIR}/io/schema/pattern-v1.rng)
set(MF_SCHEMA_C ${CMAKE_BINARY_DIR}/generated/schema_embed.c)
set(IN ${MF_SCHEMA_RNG})
set(OUT ${MF_SCHEMA_C})
include(${CMAKE_SOURCE_DIR}/io/embed.cmake)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MF_SCHEMA_RNG})
target_sources(magfold_lib PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/pattern_xml.c ${CMAKE_CURRENT_SOURCE_DIR}/csv.c
  ${CMAKE_CURRENT_SOURCE_DIR}/atomic.c ${CMAKE_CURRENT_SOURCE_DIR}/plot.c
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_util.c # helpers of plot.c, plot_panels.c, mesh_plot.c
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_panels.c ${CMAKE_CURRENT_SOURCE_DIR}/json.c
  ${CMAKE_CURRENT_SOURCE_DIR}/fe_vtu.c ${CMAKE_CURRENT_SOURCE_DIR}/fe_plot.c ${MF_SCHEMA_C})
# bytes >= 0x80 (UTF-8 in the schema's comments) do not fit a signed char literal cleanly
set_source_files_properties(${MF_SCHEMA_C} TARGET_DIRECTORY magfold_lib PROPERTIES COMPILE_OPTIONS -Wno-conversion)
# meshes: gmsh .msh, VTU, mesh pictures
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/msh.c ${CMAKE_CURRENT_SOURCE_DIR}/vtu.c
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_plot.c)
# sheet formats: FOLD (with its JSON reader), SVG crease patterns, format dispatch
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fold.c ${CMAKE_CURRENT_SOURCE_DIR}/json_read.c
  ${CMAKE_CURRENT_SOURCE_DIR}/io_fmt.c ${CMAKE_CURRENT_SOURCE_DIR}/svg_import.c ${CMAKE_CURRENT_SOURCE_DIR}/svg_curves.c ${CMAKE_CURRENT_SOURCE_DIR}/sheet_formats.c)
# design verb: before/after picture
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plot_design.c)
# folded sheets: pictures and VTU
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sheet_plot.c ${CMAKE_CURRENT_SOURCE_DIR}/sheet_vtu.c)
# Maxwell-surface-stress pictures and field VTU
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plot_field.c)
# 3D FE pictures: the deformed solid
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/solid_plot.c)
# the interactive 3D viewer (--html): its page template embedded in the library
set(MF_VIEW_HTML ${CMAKE_SOURCE_DIR}/io/viewer/view.html)
set(MF_VIEW_C ${CMAKE_BINARY_DIR}/generated/view_embed.c)
set(IN ${MF_VIEW_HTML})
set(OUT ${MF_VIEW_C})
set(VAR mf_view_html_text)
include(${CMAKE_SOURCE_DIR}/io/embed.cmake)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MF_VIEW_HTML})
set_source_files_properties(${MF_VIEW_C} TARGET_DIRECTORY magfold_lib PROPERTIES COMPILE_OPTIONS -Wno-conversion)
target_sources(magfold_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/html_view.c ${MF_VIEW_C})
