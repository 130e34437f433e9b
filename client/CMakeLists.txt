# affordance: the command-line client of affordanced (needs the generated gRPC stubs, so it is
# built with AFFORDANCE_BUILD_SERVER). The `eval` subcommand comes from eval_command.cc when it
# exists (see eval_command.h).
if(NOT AFFORDANCE_BUILD_SERVER)
  message(STATUS "affordance CLI skipped (needs AFFORDANCE_BUILD_SERVER)")
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(affordance main.cc connection.cc grpc_status.cc credentials.cc teach_commands.cc admin_commands.cc
                          scene_commands.cc server_address.cc help_text.cc mesh_entries.cc
                          review_commands.cc iso_time.cc)
# affordance_core: reading clouds and rendering scenes client-side (classify --scene --render);
# affordance_mesh: mesh files rendered by the virtual Kinect (teach, import, eval --train).
target_link_libraries(affordance PRIVATE affordance_proto affordance_grpc_health_proto
                      affordance_manifest affordance_config affordance_core affordance_buildinfo affordance_drawing
                      affordance_mesh CLI11::CLI11
                      nlohmann_json::nlohmann_json affordance_warnings)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/eval_command.cc)
  target_sources(affordance PRIVATE eval_command.cc eval_generalisation.cc eval_furniture.cc eval_output.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/eval_report.cc)
    target_sources(affordance PRIVATE eval_report.cc open_set_svg.cc)
  endif()
  target_compile_definitions(affordance PRIVATE AFFORDANCE_HAVE_EVAL_COMMAND)
  target_link_libraries(affordance PRIVATE affordance_core)
endif()
add_subdirectory(python)
