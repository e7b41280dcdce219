/* The first include of every private header of the library (engine/fe/, engine/sheet/, the
 * *_internal.h files, the kernels and helpers that are not part of a module's public mf_*.h):
 * those are for the library's own sources, built with MF_LIBRARY_BUILD, and its white-box
 * tests and benchmarks, built with MF_WHITEBOX (tests/CMakeLists.txt, bench/CMakeLists.txt).
 * cli/ and users include the public headers only (docs/architecture.md, "Modules").
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef MF_PRIVATE_H
#define MF_PRIVATE_H
#if !defined(MF_LIBRARY_BUILD) && !defined(MF_WHITEBOX)
#error "a private header of magfold_lib: include the module's public mf_*.h instead (docs/architecture.md)"
#endif
#endif
