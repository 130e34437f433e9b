# core/capture (pure C++: depth -> cloud, PGM/PPM replay) and, with the server build, the
# libfreenect adapter run against Debian's fakenect replay library.
affordance_add_test(capture_core_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/depth_to_cloud_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/replay_source_test.cc
                    LIBS affordance_core)

if(TARGET affordance_capture)
  set(AFFORDANCE_FAKENECT_LIB_DIR /usr/lib/x86_64-linux-gnu/fakenect
      CACHE PATH "Directory holding fakenect's libfreenect.so (replay without a Kinect)")
  # Child process: the real FreenectSource glue, started by freenect_source_test with fakenect
  # first in LD_LIBRARY_PATH (fakenect exits the process at a bad file, so never in-process).
  add_executable(freenect_probe ${CMAKE_CURRENT_SOURCE_DIR}/freenect_probe.cc)
  target_link_libraries(freenect_probe PRIVATE affordance_capture affordance_warnings)
  set_target_properties(freenect_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

  affordance_add_test(freenect_source_test
                      SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/freenect_source_test.cc
                      LIBS affordance_capture)
  target_compile_definitions(freenect_source_test PRIVATE
                             FREENECT_PROBE="$<TARGET_FILE:freenect_probe>"
                             FAKENECT_LIB_DIR="${AFFORDANCE_FAKENECT_LIB_DIR}")
  add_dependencies(freenect_source_test freenect_probe)
endif()
