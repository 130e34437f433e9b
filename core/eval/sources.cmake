list(APPEND AFFORDANCE_CORE_SOURCES eval/manifest.cc eval/evaluation.cc eval/scene_evaluation.cc
     eval/view_fusion_evaluation.cc eval/crop_evaluation.cc eval/sensor_model.cc
     eval/sensor_evaluation.cc)
