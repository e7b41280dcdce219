# Fitting (engine/fit.c) on the MEK: mf_residuals on hand-made and synthesized tables, mf_fit
# recovering E, its sigma against a finite-difference Jacobian and 1/sqrt(n), a bound flagged.
add_executable(test_fit test_fit.c)
target_link_libraries(test_fit PRIVATE magfold_lib)
target_compile_options(test_fit PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fit PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit.fit COMMAND test_fit)
set_tests_properties(unit.fit PROPERTIES LABELS "unit")
