# Test suites, one folder per area. Test data is found through compile definitions, never the
# working directory: TEST_DATA_DIR (tests/data, in the repository) and SHARED_DATA_DIR
# (../shared/data, optional: suites that need it skip with a message when it is absent).
include(GoogleTest)

# One precompiled header for every suite (the common headers, GoogleTest, and the gRPC and JSON
# headers the daemon suites include), built once by an empty program with the suites' flags (an
# executable like them, so -fPIE like them); not a test.
add_executable(affordance_test_pch ${CMAKE_CURRENT_SOURCE_DIR}/pch_anchor.cc)
target_link_libraries(affordance_test_pch PRIVATE Eigen3::Eigen GTest::gtest GTest::gtest_main
                                                  Threads::Threads affordance_warnings)
target_compile_options(affordance_test_pch PRIVATE -pthread)
if(AFFORDANCE_BUILD_SERVER)
  affordance_precompile(affordance_test_pch <gtest/gtest.h> <grpcpp/grpcpp.h> <nlohmann/json.hpp>)
else()
  affordance_precompile(affordance_test_pch <gtest/gtest.h>)
endif()

# ONE_PROCESS: registered as one ctest test running the whole binary (for suites sharing an
# expensive fixture, e.g. a PostgreSQL server), instead of one ctest test per gtest test.
function(affordance_add_test name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # -pthread for every suite: it defines _REENTRANT, on which the shared header must agree.
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main
                                        Threads::Threads affordance_warnings)
  target_compile_options(${name} PRIVATE -pthread)
  target_compile_definitions(${name} PRIVATE TEST_DATA_DIR="${AFFORDANCE_TEST_DATA_DIR}"
                             SHARED_DATA_DIR="${AFFORDANCE_SHARED_DATA_DIR}"
                             BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  affordance_precompile_like(${name} affordance_test_pch)
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 600)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

# Links the core plus PCL, for tests that compare against PCL as the reference.
set(AFFORDANCE_PCL_TEST_LIBS affordance_core ${PCL_LIBRARIES})

foreach(area core capture mesh drawing)
  add_subdirectory(${area})
endforeach()
if(AFFORDANCE_BUILD_SERVER)
  foreach(area storage engine server reliability client config)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
      add_subdirectory(${area})
    endif()
  endforeach()
endif()
