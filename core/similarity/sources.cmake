list(APPEND AFFORDANCE_CORE_SOURCES similarity/similarity.cc similarity/primgeom_score.cc
     similarity/similarity_memo.cc)
