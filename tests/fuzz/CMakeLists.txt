# Fuzz targets (LLVMFuzzerTestOneInput). With MF_FUZZ=ON (clang) they are libFuzzer
# binaries; otherwise they link a small driver that replays the seed corpus and a bounded
# number of deterministic random mutations, so every build exercises them.
foreach(t fuzz_pattern fuzz_csv fuzz_fold)
  if(MF_FUZZ)
    add_executable(${t} ${t}.c)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${t} ${t}.c driver.c)
  endif()
  target_link_libraries(${t} PRIVATE magfold_lib)
endforeach()
if(NOT MF_FUZZ)
  add_test(NAME fuzz.pattern COMMAND fuzz_pattern -runs=20000 ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus_pattern)
  add_test(NAME fuzz.csv COMMAND fuzz_csv -runs=20000 ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus_csv)
  add_test(NAME fuzz.fold COMMAND fuzz_fold -runs=20000 ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus_fold)
  set_tests_properties(fuzz.pattern fuzz.csv fuzz.fold PROPERTIES LABELS fuzz)
endif()
