include(GoogleTest)

# ctest runs tests side by side on few cores: OpenMP threads that spin-wait for a descheduled
# partner stall each other (measured: 10× slower at 2 threads under load), so tests use the
# passive wait policy (scripts/test.sh also exports it, which covers the validation tests).
set(PDCGM_TEST_ENV "OMP_WAIT_POLICY=passive")

# One GoogleTest binary per folder: geom (libgeom), pd (libpd, a subfolder per libpd/src folder),
# physics (validation against closed forms). Tests in physics/ and any test whose name contains
# "Validation" get the `validation` label; tests whose name contains "Reference" redo a slow
# committed reference (data/reference/README.md) and get the `reference` label, which
# scripts/test.sh (CI) leaves out unless asked (`scripts/test.sh -L reference`).
set(PDCGM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(_suite geom pd physics tools)
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_suite}/*.cpp)
  if(_src)
    add_executable(test_${_suite} ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(test_${_suite} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    # Six test files per compiler run: each test file alone spent ≈ 1.3 s of its ≈ 2.7 s on
    # the headers common to all (measured: 230 → 131 CPU-s for the four suites). Their
    # helpers in anonymous namespaces share one scope then: a name must be unique per suite.
    set_target_properties(test_${_suite} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
    target_precompile_headers(test_${_suite} PRIVATE <gtest/gtest.h> <vector> <string> <cmath> <algorithm> <map> <functional> <filesystem>)
    target_link_libraries(test_${_suite} PRIVATE pdcore pdreport GTest::gtest_main HDF5::HDF5
      Eigen3::Eigen)
    target_compile_definitions(test_${_suite} PRIVATE
      PDCGM_NIST_DIR="${PDCGM_NIST_DIR}"
      PDCGM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      PDCGM_BINARY_DIR="${CMAKE_BINARY_DIR}")
    # Tests named *Validation* (slow validation against the paper's numbers) get the
    # `validation` label in every suite, and physics/ is `validation` as a whole.
    # gtest_discover_tests splits list-valued properties into separate arguments, so each
    # test gets one label and one environment variable.
    set(_label ${_suite})
    if(_suite STREQUAL physics)
      set(_label validation)
    endif()
    gtest_discover_tests(test_${_suite}
      TEST_FILTER "-*Validation*:*Reference*"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES LABELS ${_label} ENVIRONMENT "${PDCGM_TEST_ENV}"
      DISCOVERY_TIMEOUT 60)
    gtest_discover_tests(test_${_suite}
      TEST_FILTER "*Validation*"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES LABELS validation ENVIRONMENT PDCGM_VALIDATION=1
      DISCOVERY_TIMEOUT 60)
    gtest_discover_tests(test_${_suite}
      TEST_FILTER "*Reference*"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES LABELS reference ENVIRONMENT PDCGM_VALIDATION=1
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The result files of a small made-up campaign for tests/cli/postproc.sh (written with the
# library, as pdsolve writes them: real samples cost minutes each).
add_executable(synthetic_campaign ${CMAKE_CURRENT_SOURCE_DIR}/support/synthetic_campaign.cpp)
target_link_libraries(synthetic_campaign PRIVATE pdcore)

# Command-line tests: each tests/cli/<name>.sh runs the installed-tree tools from the build dir.
file(GLOB _cli CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(_script ${_cli})
  get_filename_component(_name ${_script} NAME_WE)
  add_test(NAME cli.${_name} COMMAND bash ${_script})
  # A script named *_reference remakes a committed slow reference (label `reference`, as above).
  set(_label cli)
  if(_name MATCHES "_reference$")
    set(_label reference)
  endif()
  set_tests_properties(cli.${_name} PROPERTIES
    LABELS ${_label}
    ENVIRONMENT "${PDCGM_TEST_ENV};PDCGM_BIN=${CMAKE_BINARY_DIR}/tools;PDCGM_SOURCE_DIR=${CMAKE_SOURCE_DIR};PDCGM_NIST_DIR=${PDCGM_NIST_DIR}")
endforeach()
# The longest tests start first (a fresh build tree has no ctest cost data, and these are
# registered last): the short ones then fill the other core instead of leaving a long tail.
# Measured seconds on one of 2 busy cores.
foreach(_long cli.pipeline_smoke:300 cli.mpi:160 cli.pipeline_quickstart:120 cli.pdsolve:75)
  string(REPLACE ":" ";" _pair ${_long})
  list(GET _pair 0 _name)
  list(GET _pair 1 _cost)
  if(TEST ${_name})
    set_tests_properties(${_name} PROPERTIES COST ${_cost})
  endif()
endforeach()
# cli.mpi runs up to 3 ranks, which poll while they wait for each other: beside another test
# on 2 cores every step waits for a descheduled rank (measured: 29 s alone, 286 s beside the
# others, and it slowed them too). It takes the slots of its ranks.
if(TEST cli.mpi)
  set_tests_properties(cli.mpi PROPERTIES PROCESSORS 3)
endif()
