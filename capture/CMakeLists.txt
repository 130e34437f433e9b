# affordance_capture: the libfreenect adapter (Kinect v1) behind core::FrameSource. The only
# place that sees libfreenect. libfreenect 0.5.3 ships pkg-config only (no CMake config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)

add_library(affordance_capture STATIC freenect_source.cc)
target_include_directories(affordance_capture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_capture PUBLIC affordance_core
                      PRIVATE PkgConfig::FREENECT Threads::Threads affordance_warnings)
