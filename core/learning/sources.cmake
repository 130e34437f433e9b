list(APPEND AFFORDANCE_CORE_SOURCES learning/learner.cc learning/platt.cc learning/open_set.cc
     learning/calibration.cc learning/label_rule.cc
     learning/learner_config_check.cc)
