# Independent cross-check of the MEK engine (tests/engine/mek/independent).
# mek_ref.py is a pure-Python reimplementation of the MEK model written from its
# statement only; check_ref.py validates it against closed forms (single hinge,
# hard-magnetic elastica); compare.py runs `magfold simulate` on every shipped open-chain
# pattern and requires agreement to 0.05 deg in every fold and tip angle and 1e-3 mm in
# the tip position.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "tests/engine/mek/independent: no Python 3 interpreter, validation tests not registered")
  return()
endif()

set(MF_IND_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(MF_PATTERN_DIR ${PROJECT_SOURCE_DIR}/patterns)

# check_ref.py reads the elastica table docs/data/hard_magnetic_elastica.csv (--reference FILE).
add_test(NAME validation.mek_ref.closed_forms
         COMMAND ${Python3_EXECUTABLE} ${MF_IND_DIR}/check_ref.py --patterns ${MF_PATTERN_DIR})
set_tests_properties(validation.mek_ref.closed_forms PROPERTIES LABELS "validation;data" TIMEOUT 300)

# One comparison per shipped open-chain pattern; closed chains (clamp at the end,
# prescribed displacement) are outside the reference's scope.
file(GLOB MF_SHIPPED_PATTERNS CONFIGURE_DEPENDS ${MF_PATTERN_DIR}/*.xml)
if(TARGET magfold)
  foreach(pattern IN LISTS MF_SHIPPED_PATTERNS)
    get_filename_component(name ${pattern} NAME_WE)
    execute_process(COMMAND ${Python3_EXECUTABLE} ${MF_IND_DIR}/mek_ref.py --classify ${pattern}
                    OUTPUT_VARIABLE kind OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE rc ERROR_QUIET)
    if(NOT rc EQUAL 0)
      message(WARNING "tests/engine/mek/independent: cannot classify ${pattern}; comparing it anyway")
      set(kind open)
    endif()
    if(kind STREQUAL "open")
      add_test(NAME validation.mek_vs_ref.${name}
               COMMAND ${Python3_EXECUTABLE} ${MF_IND_DIR}/compare.py ${pattern}
                       --magfold $<TARGET_FILE:magfold>
                       --workdir ${CMAKE_CURRENT_BINARY_DIR}/compare)
      set_tests_properties(validation.mek_vs_ref.${name} PROPERTIES
        LABELS "validation" TIMEOUT 300 SKIP_RETURN_CODE 77)
    endif()
  endforeach()
else()
  message(STATUS "tests/engine/mek/independent: no magfold target, MEK comparisons not registered")
endif()
