# The knowledge engine without gRPC: a real SQLite file, real OSD clouds.
affordance_add_test(knowledge_engine_test SOURCES knowledge_engine_test.cc
                    LIBS affordance_engine affordance_config)
# The review queue (uncertain answers kept for an operator) on a real SQLite file.
affordance_add_test(review_queue_test SOURCES review_queue_test.cc
                    LIBS affordance_engine affordance_config)
