# magfold — design and simulation of magnetically actuated origami.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(magfold VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MF_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(MF_WERROR "Treat warnings as errors" ON)

# Lua's warning set, plus the prototype checks of STYLE.md §9.
set(MF_C_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes
    -Wundef -Wpointer-arith -Wcast-qual -Wwrite-strings -Wno-sign-conversion)
set(MF_CXX_WARNINGS -Wall -Wextra -Wshadow)
if(MF_WERROR)
  list(APPEND MF_C_WARNINGS -Werror)
  list(APPEND MF_CXX_WARNINGS -Werror)
endif()

if(MF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MF_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The library every executable and test links.
add_library(magfold_lib STATIC)
set_target_properties(magfold_lib PROPERTIES OUTPUT_NAME magfold)
target_compile_options(magfold_lib PRIVATE $<$<COMPILE_LANGUAGE:C>:${MF_C_WARNINGS}>
                                           $<$<COMPILE_LANGUAGE:CXX>:${MF_CXX_WARNINGS}>)
target_include_directories(magfold_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/core ${CMAKE_CURRENT_SOURCE_DIR}/pattern
  ${CMAKE_CURRENT_SOURCE_DIR}/engine ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(magfold_lib PUBLIC PkgConfig::LIBXML2 PkgConfig::CAIRO m)
target_compile_definitions(magfold_lib PRIVATE MF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" MF_LIBRARY_BUILD)

add_subdirectory(core)
add_subdirectory(pattern)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
