# The knowledge engine without gRPC: a real SQLite file, real OSD clouds.
find_package(SQLite3 REQUIRED)  # tampering with a stored blob
affordance_add_test(knowledge_engine_test SOURCES knowledge_engine_test.cc
                    LIBS affordance_engine affordance_config SQLite::SQLite3)
# The review queue (uncertain answers kept for an operator) on a real SQLite file.
affordance_add_test(review_queue_test SOURCES review_queue_test.cc
                    LIBS affordance_engine affordance_config)
