# drawing/: pictures drawn with cairo, read back with cairo (PNG pixels) and checked by format.
affordance_add_test(drawing_test SOURCES scene_picture_test.cc label_layout_test.cc
                                         eval_pictures_test.cc
                    LIBS affordance_drawing)
