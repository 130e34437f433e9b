# affordance_drawing: pictures for people, drawn with cairo (PNG, SVG or PDF by the file's
# extension): the segmented scene of `classify --scene --render`. Outside core/, which sees PCL
# and Eigen only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(affordance_drawing STATIC canvas.cc label_layout.cc scene_picture.cc eval_pictures.cc)
target_include_directories(affordance_drawing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_drawing PUBLIC affordance_core PkgConfig::CAIRO
                      PRIVATE affordance_warnings)
