# affordance_buildinfo: the `--version` text of affordanced and affordance (version, git
# revision, build type, versions of the libraries linked). The revision header is rewritten on
# every build (only when it changes), so a rebuilt binary never reports an older commit.
find_package(gRPC CONFIG REQUIRED)
find_package(Protobuf REQUIRED)

set(AFFORDANCE_BUILDINFO_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_target(
  affordance_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${AFFORDANCE_BUILDINFO_GEN}/git_revision.h -P
          ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${AFFORDANCE_BUILDINFO_GEN}/git_revision.h
  COMMENT "git revision for --version")

add_library(affordance_buildinfo STATIC version_text.cc)
add_dependencies(affordance_buildinfo affordance_git_revision)
target_include_directories(affordance_buildinfo PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${AFFORDANCE_BUILDINFO_GEN} ${PCL_INCLUDE_DIRS})
target_compile_definitions(affordance_buildinfo PRIVATE AFFORDANCE_VERSION="${PROJECT_VERSION}"
                           AFFORDANCE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(affordance_buildinfo PUBLIC gRPC::grpc++ protobuf::libprotobuf Eigen3::Eigen
                      PRIVATE affordance_warnings)
