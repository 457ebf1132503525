# SPH-HYPDIFF tests: pure physics (no LAMMPS instance), LAMMPS-instance tests, and script tests
# that run the built lmp under mpirun (rank-count agreement, restart, make-route install).
find_package(GTest REQUIRED)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

foreach(t kernel density geometry exact limiter diffusion hydro mhd)
  add_executable(test_${t} test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE sphhypdiff_physics GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${t} PRIVATE SPH_HYPDIFF_POTENTIALS="${SPH_HYPDIFF_POTENTIALS}"
                            SPH_HYPDIFF_TEST_DATA="${TEST_DATA}")
  add_test(NAME unit_${t} COMMAND test_${t})
  list(APPEND SPH_HYPDIFF_TEST_TARGETS test_${t})
endforeach()

foreach(t foundation diffusion hydro mhd robustness keywords)
  add_executable(test_lammps_${t} test_lammps_${t}.cpp lmp_main.cpp)
  target_link_libraries(test_lammps_${t} PRIVATE lammps GTest::gtest MPI::MPI_CXX)
  target_compile_definitions(test_lammps_${t} PRIVATE SPH_HYPDIFF_TEST_DATA="${TEST_DATA}")
  add_test(NAME lammps_${t} COMMAND test_lammps_${t})
  set_tests_properties(lammps_${t} PROPERTIES ENVIRONMENT "LAMMPS_POTENTIALS=${SPH_HYPDIFF_POTENTIALS}")
  list(APPEND SPH_HYPDIFF_TEST_TARGETS test_lammps_${t})
endforeach()

# rank-count agreement (1, 2, 4 ranks) and restart round trip, with the built lmp
add_test(NAME mpi_ranks_and_restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_restart.sh $<TARGET_FILE:lmp> ${TEST_DATA})
add_test(NAME install_sh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_sh.sh ${SPH_HYPDIFF_DIR})

# the diffusion, hydro (Sod) and MHD (Alfven, field loop, Orszag-Tang) examples at small N:
# thresholds, convergence, leak, conservation (~3 min)
# the MHD checks import numpy (the examples' analysis scripts): Debian's python3, which
# tools/bootstrap.sh gives python3-numpy, rather than another python3 first on PATH
find_program(SPH_HYPDIFF_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_HYPDIFF_PYTHON)
  set(SPH_HYPDIFF_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME examples_diffusion
         COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_examples.py $<TARGET_FILE:lmp>
                 ${CMAKE_SOURCE_DIR}/examples)
# seeded fuzz test of every style's keywords (issue 11 §3): 300 short runs on the test glass, each
# must end in an ERROR or a finite run, never a crash, hang or NaN (~1 min; standard library only)
add_test(NAME fuzz_styles
         COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_styles.py $<TARGET_FILE:lmp> ${TEST_DATA}
                 --seed 1 --runs 300)
set_tests_properties(fuzz_styles PROPERTIES TIMEOUT 900)

# the stability suite (tools/stability, tests.md §6 and issue 11 §2): every stiff and extreme case
# PASSes, the expected failures are detected (exit 1 otherwise); the 1e5-step run is left out
add_test(NAME stability_suite
         COMMAND ${CMAKE_COMMAND} -E env HYPDIFF_STABILITY_OUT=${CMAKE_CURRENT_BINARY_DIR}/stability_out
                 ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/stability/stability.py
                 --lmp $<TARGET_FILE:lmp> --skip-long)
set_tests_properties(stability_suite PROPERTIES TIMEOUT 900)

# the MTI's linear growth rate (tools/mti/mti_linear.py checks its limits when it runs)
add_test(NAME mti_linear COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/mti/mti_linear.py)
# the layer's global linear eigenproblem and initial-value problem against their limits (local cubic,
# walls at the band's edges, fast and slow conduction, grid convergence, expm)
add_test(NAME mti_eigen COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/mti/mti_eigen.py selftest)
set_tests_properties(mti_eigen PROPERTIES TIMEOUT 600)

# the thermal (entropy) mode's dispersion relations, Fourier cubic and telegraph quartic (tools/thermal)
add_test(NAME thermal_mode_theory COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/thermal/thermal_mode.py --selftest)
# the report's "which method when" section builds from the committed sweep (into the build folder)
add_test(NAME which_method_report COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/report/which_method.py
         --out ${CMAKE_BINARY_DIR}/unittest/which_method)
# the MTI report's long runs build from the committed nx 32 histories (examples/mti/results)
add_test(NAME mti_long_report COMMAND ${SPH_HYPDIFF_PYTHON} ${CMAKE_SOURCE_DIR}/tools/report/mti_report.py
         --mode long --out ${CMAKE_BINARY_DIR}/unittest/mti_long)

# SPH_HYPDIFF_ARCH: the tests' Eigen code with the same instruction set as the package's
if(SPH_HYPDIFF_ARCH)
  foreach(tgt ${SPH_HYPDIFF_TEST_TARGETS})
    target_compile_options(${tgt} PRIVATE -march=${SPH_HYPDIFF_ARCH})
  endforeach()
endif()
# SPH_HYPDIFF_SANITIZE: the test executables are instrumented too, and every test (the script tests
# run the instrumented lmp) gets the sanitizer runtime options
if(SPH_HYPDIFF_SANITIZE)
  foreach(tgt ${SPH_HYPDIFF_TEST_TARGETS})
    target_compile_options(${tgt} PRIVATE ${SPH_HYPDIFF_SAN_COMPILE})
    target_link_options(${tgt} PRIVATE ${SPH_HYPDIFF_SAN_LINK})
  endforeach()
  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(tst ${_tests})
    set_property(TEST ${tst} APPEND PROPERTY ENVIRONMENT ${SPH_HYPDIFF_SAN_ENV})
  endforeach()
endif()
