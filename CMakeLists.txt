# SPH-HYPDIFF: builds LAMMPS with the SPH-HYPDIFF package compiled in, plus the package's tests.
#
#   cmake -S . -B build [-DLAMMPS_SOURCE_DIR=/path/to/lammps]   (default: fetched Debian trixie source)
#   cmake --build build -j2 && ctest --test-dir build
#
# No LAMMPS file is edited: LAMMPS collects its style headers in GLOBAL properties that it appends to,
# so our headers are registered before add_subdirectory() and our sources are added to its target.
cmake_minimum_required(VERSION 3.16)
project(SPH_HYPDIFF LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM} CACHE STRING "")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM} CACHE STRING "")
endif()

option(SPH_HYPDIFF_TESTS "Build the SPH-HYPDIFF unit and regression tests" ON)
option(SPH_HYPDIFF_BENCH "Build the SPH-HYPDIFF micro benchmarks" OFF)
# ASan + UBSan on the package's own sources and the tests only (LAMMPS' objects stay uninstrumented,
# so the build is nearly as fast as the normal one); the executables link the sanitizer runtimes.
# Use a build folder of its own: tools/bootstrap.sh asan (build-asan/) configures and tests it.
# e.g. native (the build machine's vector units: AVX2/AVX-512 on current x86) for a cluster build;
# empty: the compiler's default target (portable binaries, CI)
set(SPH_HYPDIFF_ARCH "" CACHE STRING "Compile the SPH-HYPDIFF sources with -march=<value> (empty: default)")
option(SPH_HYPDIFF_SANITIZE "Instrument the SPH-HYPDIFF sources and tests with -fsanitize=address,undefined" OFF)
set(SPH_HYPDIFF_SAN_COMPILE -fsanitize=address,undefined -fno-omit-frame-pointer -O1 -g)
set(SPH_HYPDIFF_SAN_LINK -fsanitize=address,undefined)
# the runtime options every test gets (ctest ENVIRONMENT); LAMMPS and Open MPI leak at exit
set(SPH_HYPDIFF_SAN_ENV "ASAN_OPTIONS=detect_leaks=0"
                        "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

include(cmake/LammpsSource.cmake)       # sets LAMMPS_TOP (a LAMMPS checkout with cmake/ and src/)

# ---- LAMMPS options: MPI, the SPH package (in-LAMMPS baseline), nothing that downloads ----
set(BUILD_MPI ON CACHE BOOL "" FORCE)
set(BUILD_OMP OFF CACHE BOOL "" FORCE)
set(PKG_SPH ON CACHE BOOL "" FORCE)
set(DOWNLOAD_POTENTIALS OFF CACHE BOOL "" FORCE)
set(WITH_JPEG OFF CACHE BOOL "" FORCE)
set(WITH_PNG OFF CACHE BOOL "" FORCE)
set(WITH_FFMPEG OFF CACHE BOOL "" FORCE)
set(LAMMPS_INSTALL_RPATH ON CACHE BOOL "" FORCE)

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- our styles: register headers the way LAMMPS' FindStyleHeaders would ----
set(SPH_HYPDIFF_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/SPH-HYPDIFF)
file(GLOB SPH_HYPDIFF_SOURCES CONFIGURE_DEPENDS ${SPH_HYPDIFF_DIR}/*.cpp)
file(GLOB SPH_HYPDIFF_HEADERS CONFIGURE_DEPENDS ${SPH_HYPDIFF_DIR}/*.h)
foreach(kind PAIR FIX COMPUTE COMMAND)
  string(TOLOWER ${kind} prefix)
  foreach(hdr ${SPH_HYPDIFF_HEADERS})
    file(STRINGS ${hdr} is_style LIMIT_COUNT 1 REGEX "${kind}_CLASS")
    if(is_style)
      set_property(GLOBAL APPEND PROPERTY ${kind} ${hdr})
    endif()
  endforeach()
endforeach()

add_subdirectory(${LAMMPS_TOP}/cmake ${CMAKE_BINARY_DIR}/lammps)

target_sources(lammps PRIVATE ${SPH_HYPDIFF_SOURCES})
target_include_directories(lammps PUBLIC $<BUILD_INTERFACE:${SPH_HYPDIFF_DIR}>)
target_link_libraries(lammps PUBLIC Eigen3::Eigen)
# The pure physics functions are compiled once more, alone, for tests that need no LAMMPS instance.
add_library(sphhypdiff_physics STATIC
  ${SPH_HYPDIFF_DIR}/hypdiff_kernel.cpp ${SPH_HYPDIFF_DIR}/hypdiff_density.cpp
  ${SPH_HYPDIFF_DIR}/hypdiff_exact.cpp)
target_include_directories(sphhypdiff_physics PUBLIC ${SPH_HYPDIFF_DIR})
target_link_libraries(sphhypdiff_physics PUBLIC Eigen3::Eigen)
# options of the package's own sources (and the tests): an instruction set, the sanitizers
set(SPH_HYPDIFF_SOURCE_OPTIONS)
if(SPH_HYPDIFF_ARCH)
  list(APPEND SPH_HYPDIFF_SOURCE_OPTIONS -march=${SPH_HYPDIFF_ARCH})
  message(STATUS "SPH-HYPDIFF: package sources and tests with -march=${SPH_HYPDIFF_ARCH}")
endif()
if(SPH_HYPDIFF_SANITIZE)
  list(APPEND SPH_HYPDIFF_SOURCE_OPTIONS ${SPH_HYPDIFF_SAN_COMPILE})
endif()
if(SPH_HYPDIFF_SOURCE_OPTIONS)
  # per source (the lammps target is defined in LAMMPS' cmake folder: TARGET_DIRECTORY reaches it)
  set_source_files_properties(${SPH_HYPDIFF_SOURCES} TARGET_DIRECTORY lammps
                              PROPERTIES COMPILE_OPTIONS "${SPH_HYPDIFF_SOURCE_OPTIONS}")
  target_compile_options(sphhypdiff_physics PRIVATE ${SPH_HYPDIFF_SOURCE_OPTIONS})
endif()
if(SPH_HYPDIFF_SANITIZE)
  target_link_options(lmp PRIVATE ${SPH_HYPDIFF_SAN_LINK})
  message(STATUS "SPH-HYPDIFF: ASan+UBSan on the package sources and tests (LAMMPS not instrumented)")
endif()

set(SPH_HYPDIFF_LMP $<TARGET_FILE:lmp>)
set(SPH_HYPDIFF_POTENTIALS ${CMAKE_CURRENT_SOURCE_DIR}/potentials)

if(SPH_HYPDIFF_TESTS)
  enable_testing()
  add_subdirectory(unittest)
endif()
if(SPH_HYPDIFF_BENCH)
  add_subdirectory(bench)
endif()
