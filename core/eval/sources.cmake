list(APPEND AFFORDANCE_CORE_SOURCES eval/manifest.cc eval/evaluation.cc eval/scene_evaluation.cc
     eval/view_fusion_evaluation.cc eval/open_set_metrics.cc)
