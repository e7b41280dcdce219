# The repository is self-contained: no tracked file names a path outside it (the shared
# folder beside it, an absolute path of a machine). Labelled data: CI also runs it in a lone copy.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME repo.paths COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_paths.py ${PROJECT_SOURCE_DIR})
add_test(NAME repo.paths_selftest COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_paths.py --self-test)
set_tests_properties(repo.paths repo.paths_selftest PROPERTIES LABELS "repo;data")
