# 3D FE kernel tests (engine/fe3d/): the P2 tetrahedron, quadrature, materials, element, patch test.
add_executable(test_fe3d_kernel test_fe3d_kernel.c)
target_link_libraries(test_fe3d_kernel PRIVATE magfold_lib)
target_include_directories(test_fe3d_kernel PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_kernel PRIVATE ${MF_C_WARNINGS})
foreach(g shape quadrature material element patch mixed)
  add_test(NAME fe3d.${g} COMMAND test_fe3d_kernel ${g})
  set_tests_properties(fe3d.${g} PROPERTIES LABELS "fe;unit")
endforeach()

# 3D FE solver: gradient of the assembly, the clamped rod against the hard-magnetic elastica.
add_executable(test_fe3d_rod test_fe3d_rod.c)
target_link_libraries(test_fe3d_rod PRIVATE magfold_lib)
target_include_directories(test_fe3d_rod PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_rod PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fe3d_rod PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME fe3d.solver_gradient COMMAND test_fe3d_rod gradient)
set_tests_properties(fe3d.solver_gradient PROPERTIES LABELS "fe;unit")
add_test(NAME fe3d.rod COMMAND test_fe3d_rod rod)
set_tests_properties(fe3d.rod PROPERTIES LABELS "validation;fe;slow" TIMEOUT 600)   # slow: the sanitizer stage runs the solver through fe3d.solver_gradient
# the clamp's Poisson restraint at nu = 0.45: stiffer than the elastica by an end effect that halves as L/h doubles
add_test(NAME fe3d.clamp_restraint COMMAND test_fe3d_rod clamp)
set_tests_properties(fe3d.clamp_restraint PROPERTIES LABELS "validation;fe;slow" TIMEOUT 300)
add_test(NAME fe3d.solver_gradient_mixed COMMAND test_fe3d_rod gradient_mixed)
set_tests_properties(fe3d.solver_gradient_mixed PROPERTIES LABELS "fe;unit")
# near-incompressibility (nu = 0.4995) with the beam clamp: the mixed form within 1 % of the elastica, the displacement
# form locked; the two forms converging together at nu = 0.3
add_test(NAME fe3d.locking COMMAND test_fe3d_rod locking)
set_tests_properties(fe3d.locking PROPERTIES LABELS "validation;fe;slow" TIMEOUT 900)

# the 3D engine through mf_model: the facade's choice, parameters and views; a wide strip vs the 2D plane-strain FE
add_executable(test_fe3d_strips test_fe3d_strips.c)
target_link_libraries(test_fe3d_strips PRIVATE magfold_lib)
target_include_directories(test_fe3d_strips PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_strips PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fe3d_strips PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME fe3d.facade COMMAND test_fe3d_strips facade)
set_tests_properties(fe3d.facade PROPERTIES LABELS "fe;unit")
add_test(NAME fe3d.wide_strip COMMAND test_fe3d_strips wide)
set_tests_properties(fe3d.wide_strip PROPERTIES LABELS "validation;fe;slow" TIMEOUT 900)

# the 18-node wedge (engine/fe3d/fe3d_wedge.c): shape, rule, element derivatives and spectrum, patch test
add_executable(test_fe3d_wedge test_fe3d_wedge.c)
target_link_libraries(test_fe3d_wedge PRIVATE magfold_lib)
target_include_directories(test_fe3d_wedge PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_include_directories(test_fe3d_wedge PRIVATE ${CMAKE_SOURCE_DIR}/io)
target_compile_options(test_fe3d_wedge PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fe3d_wedge PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(g shape quadrature element patch sheet)
  add_test(NAME fe3d.wedge_${g} COMMAND test_fe3d_wedge ${g})
  set_tests_properties(fe3d.wedge_${g} PROPERTIES LABELS "fe;unit")
endforeach()
# a crease slab's fold stiffness against L D / w (dense solves of 700 and 3500 DoFs)
add_test(NAME fe3d.wedge_crease COMMAND test_fe3d_wedge crease)
set_tests_properties(fe3d.wedge_crease PROPERTIES LABELS "validation;fe;slow" TIMEOUT 300)   # dense solves; the sanitizer stage has the wedge through fe3d.wedge_*
# Zhao et al. 2019's cantilever in 3D against the digitized experiment
add_test(NAME fe3d.zhao2019 COMMAND test_fe3d_strips zhao)
set_tests_properties(fe3d.zhao2019 PROPERTIES LABELS "validation;fe;slow" TIMEOUT 900)
# convergence rates of the P2 tetrahedron by a manufactured solution (linear elasticity, three gmsh meshes)
add_executable(test_fe3d_mms test_fe3d_mms.c)
target_link_libraries(test_fe3d_mms PRIVATE magfold_lib)
target_include_directories(test_fe3d_mms PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_mms PRIVATE ${MF_C_WARNINGS})
add_test(NAME fe3d.mms COMMAND test_fe3d_mms)
set_tests_properties(fe3d.mms PROPERTIES LABELS "validation;fe" TIMEOUT 300)

# sheets in 3D (`--engine fe` on a crease pattern): the facade and its views; the single-crease flap against the
# bar-and-hinge engine and the closed form of a magnetic hinge
add_executable(test_fe3d_sheet test_fe3d_sheet.c)
target_link_libraries(test_fe3d_sheet PRIVATE magfold_lib)
target_include_directories(test_fe3d_sheet PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_sheet PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fe3d_sheet PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME fe3d.sheet_facade COMMAND test_fe3d_sheet facade)
set_tests_properties(fe3d.sheet_facade PROPERTIES LABELS "fe;unit")
add_test(NAME fe3d.sheet_flap COMMAND test_fe3d_sheet flap)
set_tests_properties(fe3d.sheet_flap PROPERTIES LABELS "validation;fe;slow" TIMEOUT 900)

# end supports in 3D (engine/fe3d/fe3d_supports.c): a displaced end's reaction against dPi_eq/dd, a clamped end's share of
# the weight; the bistable snap-strip.xml by arc-length in 3D against the 2D FE (plane strain, plane stress)
add_executable(test_fe3d_supports test_fe3d_supports.c)
target_link_libraries(test_fe3d_supports PRIVATE magfold_lib)
target_include_directories(test_fe3d_supports PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_supports PRIVATE ${MF_C_WARNINGS})
target_compile_definitions(test_fe3d_supports PRIVATE MF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME fe3d.supports COMMAND test_fe3d_supports supports)
set_tests_properties(fe3d.supports PROPERTIES LABELS "fe;unit")
add_test(NAME fe3d.snap_strip COMMAND test_fe3d_supports snap)
set_tests_properties(fe3d.snap_strip PROPERTIES LABELS "validation;fe;slow" TIMEOUT 1800)   # 162 s (h = 1.25 mm, mixed u-p)

# 3D magnetostatics (engine/fe3d/fe3d_mag.c): the empty box, the sphere's and a prolate spheroid's demagnetising
# factors against the closed forms, the box rule, a rigid magnet's Maxwell-stress torque
add_executable(test_fe3d_mag test_fe3d_mag.c)
target_link_libraries(test_fe3d_mag PRIVATE magfold_lib)
target_include_directories(test_fe3d_mag PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_mag PRIVATE ${MF_C_WARNINGS})
foreach(g mesh empty sphere exterior box ellipsoid cube torque motion extend alloc)
  add_test(NAME fe3d.mag_${g} COMMAND test_fe3d_mag ${g})
  set_tests_properties(fe3d.mag_${g} PROPERTIES LABELS "validation;fe;mss" TIMEOUT 300)
endforeach()

# the Maxwell-stress method in 3D (engine/fe3d/fe3d_mss.c): self-field 0 against the energy method (the
# difference Timoshenko's shear deflection, as (h/L)^2), the self-field's forces internal, the two
# accelerators' equilibria; the air motion's base and the equilibrium on two meshes (slow: 15 s)
add_executable(test_fe3d_mss test_fe3d_mss.c)
target_link_libraries(test_fe3d_mss PRIVATE magfold_lib)
target_include_directories(test_fe3d_mss PRIVATE ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(test_fe3d_mss PRIVATE ${MF_C_WARNINGS})
foreach(g applied self)
  add_test(NAME fe3d.mss_${g} COMMAND test_fe3d_mss ${g})
  set_tests_properties(fe3d.mss_${g} PROPERTIES LABELS "validation;fe;mss" TIMEOUT 300)
endforeach()
add_test(NAME fe3d.mss_rebase COMMAND test_fe3d_mss rebase)
set_tests_properties(fe3d.mss_rebase PROPERTIES LABELS "validation;fe;mss;slow" TIMEOUT 300)
# the command line: simulate --dim 3 --method mss runs and says what it did
add_test(NAME fe3d.mss_cli COMMAND magfold simulate ${CMAKE_CURRENT_SOURCE_DIR}/rod-mss.xml --engine fe --dim 3 --layers 1
         --method mss --air-box 3 -q)
set_tests_properties(fe3d.mss_cli PROPERTIES LABELS "fe;mss;e2e" TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "10.00 +7\\.6[0-9]+ +1\\.9[0-9]+ +stable.*MSS: [0-9]+ air elements, self-field 1, [0-9]+ staggered")
