affordance_add_test(virtual_sensor_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_kinect_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_render_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_mesh_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_scene_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_room_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/virtual_sensor_tof_test.cc
                    LIBS affordance_core)
