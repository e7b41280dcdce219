add_executable(magfold main.c cli_util.c model_opts.c help.c progress.c cmd_info.c cmd_simulate.c cmd_fit.c cmd_design.c)
# geometry and meshing verb
target_sources(magfold PRIVATE cmd_mesh.c)
# sheet formats
target_sources(magfold PRIVATE cmd_convert.c cmd_sheet_info.c)
target_link_libraries(magfold PRIVATE magfold_lib)
target_compile_options(magfold PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(magfold PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# build/magfold, as the README says
set_target_properties(magfold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
