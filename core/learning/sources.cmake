list(APPEND AFFORDANCE_CORE_SOURCES learning/learner.cc)
