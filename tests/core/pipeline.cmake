affordance_add_test(object_isolation_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/object_isolation_test.cc
                    LIBS affordance_core)
# Crops of the labelled mOSD learn frames (skipped without ../shared/data).
affordance_add_test(crop_osd_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/crop_osd_test.cc
                    LIBS affordance_core)
# Surface split of organized crops: synthetic patches and rendered furniture rooms.
affordance_add_test(surface_split_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/surface_split_test.cc
                    LIBS affordance_core)
# The large-object profile's gate: rendered furniture rooms and table-top scenes, mOSD objects.
affordance_add_test(large_object_profile_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/large_object_profile_test.cc
                    LIBS affordance_core)
