list(APPEND AFFORDANCE_CORE_SOURCES eval/evaluation.cc eval/scene_evaluation.cc
     eval/view_fusion_evaluation.cc eval/mesh_samples.cc eval/crop_evaluation.cc
     eval/sensor_model.cc eval/sensor_evaluation.cc eval/open_set_metrics.cc
     eval/describe_variants.cc eval/furniture_evaluation.cc eval/self_views.cc)
