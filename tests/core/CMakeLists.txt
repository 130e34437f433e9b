# One fragment per core module, each owned with its module: <module>.cmake calls affordance_add_test.
foreach(module io search preprocess primgeom registration descriptor similarity learning
               pipeline eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake)
  endif()
endforeach()
