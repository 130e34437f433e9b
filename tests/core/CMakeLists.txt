# One fragment per core module, each owned with its module: <module>.cmake calls affordance_add_test.
set(AFFORDANCE_TEST_MODULES "" CACHE STRING
    "Restrict the core test modules built (empty = all), e.g. \"learning;similarity\"")
foreach(module io search geometry preprocess primgeom registration fusion descriptor similarity learning scene
               virtual_sensor pipeline eval)
  if(AFFORDANCE_TEST_MODULES AND NOT module IN_LIST AFFORDANCE_TEST_MODULES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
# Status / StatusOr: checked access and the propagation macros.
affordance_add_test(status_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/status_test.cc
                    LIBS affordance_core)
# ParallelFor and its pool of helper threads against the serial loop.
affordance_add_test(worker_pool_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/worker_pool_test.cc
                    LIBS affordance_core)
