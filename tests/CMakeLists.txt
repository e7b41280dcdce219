# Test tree: it mirrors the source tree (pattern/, engine/<part>/, io/, cli/), plus the
# whole-program folders e2e/, faults/, fuzz/, repo/ and the shared harness in common/.
# tests/README.md says where the test of each feature is.
# Labels: unit, validation, io, e2e, fuzz, slow, repo, and one per part (fe, mss, sheet, design,
# mesh, cli, faults); data: the tests that read files of the repository's docs/data/ (and the
# path check), which CI runs again in a copy of the tracked tree with nothing beside it.

# the shared C harness (test_util.h, test_files.h) and in-code builders (build_pattern.h, sheet_build.h)
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/common)
# tests are white-box: they may include the library's private headers (core/mf_private.h)
add_compile_definitions(MF_WHITEBOX)

# Under the sanitizers every test uses the one suppression file (system libraries that keep
# memory until exit), unless the caller's environment sets LSAN_OPTIONS already (.ci/run does,
# to the same file).
if(MF_SANITIZE)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/lsan_env.cmake
    "if(NOT DEFINED ENV{LSAN_OPTIONS})\n"
    "  set(ENV{LSAN_OPTIONS} \"suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/lsan_env.cmake)
endif()

add_subdirectory(pattern)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(e2e)
add_subdirectory(faults)
add_subdirectory(fuzz)
add_subdirectory(repo)
add_subdirectory(bench)
