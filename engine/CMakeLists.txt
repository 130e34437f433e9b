# affordance_engine: the knowledge base as a service, free of any transport (no gRPC, no
# Protobuf): teach, forget, classify, list, backup over core + storage, with the daemon's
# configuration. server/ adapts it to gRPC.
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 content hashes (engine/sha256.h)

add_library(affordance_engine STATIC knowledge_engine.cc engine_teach.cc engine_classify.cc
                                     engine_inspect.cc engine_follow.cc input_rules.cc describe_timed.cc
                                     calibration_state.cc sha256.cc review_queue.cc review_writer.cc engine_review.cc
                                     engine_clouds.cc)
target_link_libraries(affordance_engine
                      PUBLIC affordance_config affordance_storage affordance_core
                      PRIVATE spdlog::spdlog OpenSSL::Crypto affordance_warnings)
