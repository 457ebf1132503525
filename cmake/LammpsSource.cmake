# Locate the LAMMPS source: -DLAMMPS_SOURCE_DIR=<checkout> (its top folder or its src/), or else the
# default, Debian trixie's lammps source package (4 Feb 2025), fetched and checksum-verified by
# tools/fetch_lammps.sh into a cache outside the build folder (SPH_HYPDIFF_CACHE, default
# ~/.cache/sph-hypdiff), so a clean rebuild never downloads again.
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS checkout to build against (empty: fetch the default)")

if(LAMMPS_SOURCE_DIR)
  get_filename_component(_lmp_dir "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
  if(EXISTS "${_lmp_dir}/cmake/CMakeLists.txt")
    set(LAMMPS_TOP "${_lmp_dir}")
  elseif(EXISTS "${_lmp_dir}/../cmake/CMakeLists.txt")
    get_filename_component(LAMMPS_TOP "${_lmp_dir}/.." ABSOLUTE)
  else()
    message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} holds no LAMMPS checkout "
                        "(expected cmake/CMakeLists.txt in it or its parent)")
  endif()
else()
  execute_process(COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/../tools/fetch_lammps.sh
                  OUTPUT_VARIABLE _fetch_out RESULT_VARIABLE _fetch_rc)
  if(NOT _fetch_rc EQUAL 0)
    message(FATAL_ERROR "tools/fetch_lammps.sh failed (rc=${_fetch_rc}); pass -DLAMMPS_SOURCE_DIR=<checkout>")
  endif()
  string(STRIP "${_fetch_out}" _fetch_out)
  string(REGEX REPLACE ".*\n" "" LAMMPS_TOP "${_fetch_out}")
endif()

file(STRINGS "${LAMMPS_TOP}/src/version.h" _lmp_version REGEX "LAMMPS_VERSION")
message(STATUS "SPH-HYPDIFF: building against LAMMPS at ${LAMMPS_TOP} (${_lmp_version})")
if(NOT EXISTS "${LAMMPS_TOP}/src/fix_property_atom.h" OR NOT EXISTS "${LAMMPS_TOP}/src/SPH/pair_sph_rhosum.h")
  message(FATAL_ERROR "LAMMPS at ${LAMMPS_TOP} lacks fix property/atom or the SPH package")
endif()
