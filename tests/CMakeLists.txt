include(Catch)

add_library(iksph_test_main OBJECT support/catch_main.cpp)
target_link_libraries(iksph_test_main PUBLIC Catch2::Catch2)

# Unit and property tests of the engine, fast: `ctest -L unit`.
add_executable(iksph_unit_tests
  unit/particles/test_particle_store.cpp
  unit/neighbours/test_neighbours.cpp
  unit/neighbours/test_colouring.cpp
  unit/neighbours/test_pair_loop.cpp
  unit/neighbours/test_sort.cpp
  unit/kernels/test_cubic_spline.cpp
  unit/physics/test_conservation.cpp
  unit/physics/test_time_convergence.cpp
  unit/physics/test_hard_cases.cpp
  unit/physics/test_stress_rate.cpp
  unit/physics/test_rate_pair_lanes.cpp
  unit/physics/test_hourglass_lanes.cpp
  unit/physics/test_rate_pair_brute_force.cpp
  unit/scene/test_scene_parser.cpp
  unit/scene/test_scene_warnings.cpp
  unit/scene/test_shared_lattice.cpp
  unit/scene/test_rings.cpp
  unit/failure/test_failure_criterion.cpp
  unit/failure/test_coupling.cpp
  unit/excavation/test_killing.cpp
  unit/cracks/test_cracks.cpp
  unit/io/test_vtu_roundtrip.cpp
  unit/io/test_profiles.cpp
  unit/boundaries/test_boundary_layers.cpp
  unit/sim/test_modules_off.cpp
  unit/materials/test_models.cpp
  unit/app/test_thread_governor.cpp
  unit/app/test_strength_reduction.cpp
  unit/app/test_safety_trial.cpp
)
target_include_directories(iksph_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(iksph_unit_tests PRIVATE IKSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(iksph_unit_tests PRIVATE iksph_engine iksph_test_main Catch2::Catch2)
catch_discover_tests(iksph_unit_tests EXTRA_ARGS --warn NoTests PROPERTIES LABELS unit)

# Verification against analytical solutions; seconds each: `ctest -L verification`.
add_executable(iksph_verification_tests
  verification/test_elastic_waves.cpp
  verification/test_geostatic.cpp
  verification/test_cantilever.cpp
  verification/test_stress_boundary.cpp
  verification/test_driven_bodies.cpp
  verification/test_hourglass.cpp
  verification/test_corrected_formulation.cpp
  verification/test_balanced_start.cpp
)
target_include_directories(iksph_verification_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(iksph_verification_tests PRIVATE IKSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(iksph_verification_tests PRIVATE iksph_engine iksph_test_main Catch2::Catch2)
catch_discover_tests(iksph_verification_tests EXTRA_ARGS --warn NoTests PROPERTIES LABELS verification)
# The long checks, hidden from the default run (Catch's "[.]"): `ctest --test-dir build/release -L long`.
add_test(NAME long_checks COMMAND iksph_verification_tests "[long]")
set_tests_properties(long_checks PROPERTIES LABELS long)

# The real program on real scenes, reduced: `ctest -L cases`.
add_test(NAME cli_run_check_and_refusals
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_cli.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_check_and_refusals PROPERTIES LABELS cases)
add_test(NAME cli_bad_scenes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_bad_scenes.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_bad_scenes PROPERTIES LABELS cases)
add_test(NAME shipped_scenes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_shipped_scenes.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(shipped_scenes PROPERTIES LABELS cases)
add_test(NAME cli_reliability
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_reliability.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_reliability PROPERTIES LABELS cases)
# The crack plate against the finite-element reference (issue 5), about 15 s.
add_test(NAME crack_plate_against_fe
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_crack_plate_fe.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(crack_plate_against_fe PROPERTIES LABELS verification)
# The plate with a hole under uniaxial load, both formulations, on the lattice and on rings
# (issue #17), some 15 s; and at
# twice the resolution, about a minute: a long check.
add_test(NAME plate_hole_against_fe
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_plate_hole_fe.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(plate_hole_against_fe PROPERTIES LABELS verification)
add_test(NAME plate_hole_against_fe_fine
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_plate_hole_fe.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR} --fine)
set_tests_properties(plate_hole_against_fe_fine PROPERTIES LABELS long)
# The reduced pit with walls against the source's findings it reproduces (issue 6), a few s.
add_test(NAME pit_findings
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_pit_findings.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(pit_findings PROPERTIES LABELS cases)
# The column of aluminium bars collapsing, against Bui et al.'s experiment and Nguyen et al.'s
# fit (issue 18), about 21 s on 2 cores.
add_test(NAME column_collapse
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_column_collapse.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(column_collapse PROPERTIES LABELS verification SKIP_RETURN_CODE 77)
# a = 0.5 at dx = 0.83 mm, where the run-out is resolved, and a = 1 there: long checks.
add_test(NAME column_collapse_fine
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_column_collapse_fine.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(column_collapse_fine PROPERTIES LABELS long)
add_test(NAME column_collapse_fine_a1
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_column_collapse_fine.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR} 1)
set_tests_properties(column_collapse_fine_a1 PROPERTIES LABELS long)
# The walled plastic pit's balanced start in the corrected formulation: a long check.
add_test(NAME pit_walls_plastic_balance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_pit_balance.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(pit_walls_plastic_balance PROPERTIES LABELS long)
# The slow undrained cut against limit analysis (issue 18), about 11 s.
add_test(NAME undrained_cut
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_undrained_cut.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(undrained_cut PROPERTIES LABELS verification SKIP_RETURN_CODE 77)
# A strip footing's limit pressure against Prandtl and Prandtl-Reissner (issue 18), ~2.5 min.
add_test(NAME strip_footing
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_strip_footing.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(strip_footing PROPERTIES LABELS verification SKIP_RETURN_CODE 77)

add_test(NAME safety_cli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_safety_cli.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(safety_cli PROPERTIES LABELS cases)
add_test(NAME safety_references
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cases/test_safety.sh $<TARGET_FILE:iksph> ${PROJECT_SOURCE_DIR})
set_tests_properties(safety_references PROPERTIES LABELS verification SKIP_RETURN_CODE 77)
