# Faults: hangs, memory limits (label "faults").
find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(t continuation memlimit meshmem alloc outputs large badinput)
  add_test(NAME faults.${t} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
           $<TARGET_FILE:magfold> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-${t})
  set_tests_properties(faults.${t} PROPERTIES LABELS faults TIMEOUT 900)
endforeach()
# under a sanitizer the address space is reserved for shadow memory: a limit means nothing
if(MF_SANITIZE)
  set_tests_properties(faults.memlimit faults.meshmem PROPERTIES DISABLED TRUE)
  set_tests_properties(faults.badinput PROPERTIES ENVIRONMENT "MF_TEST_SANITIZED=1")
endif()
