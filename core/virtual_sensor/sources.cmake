list(APPEND AFFORDANCE_CORE_SOURCES virtual_sensor/triangle_mesh.cc virtual_sensor/primitive_meshes.cc
     virtual_sensor/scene_faces.cc virtual_sensor/rasterizer.cc virtual_sensor/ray_caster.cc
     virtual_sensor/kinect_model.cc virtual_sensor/view_sampling.cc virtual_sensor/mesh_views.cc
     virtual_sensor/tabletop_scene.cc virtual_sensor/tof_model.cc virtual_sensor/depth_sensor.cc
     virtual_sensor/furniture_room.cc virtual_sensor/sensor_render.cc)
