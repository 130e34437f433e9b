list(APPEND AFFORDANCE_CORE_SOURCES preprocess/preprocess.cc)
