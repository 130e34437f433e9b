"""Python client of affordanced (the affordance.v1 gRPC service).

The stubs affordance.v1.affordance_pb2(_grpc) are generated at build time into <build>/python
(client/python/CMakeLists.txt); put that directory and client/python on PYTHONPATH.

    from affordance_client import Client
    client = Client("127.0.0.1:50051")
    answer = client.classify_file("object.pcd")
    print(answer.labels[0].label, answer.labels[0].score)
"""
from .client import DEFAULT_ADDRESS, Client, with_default_port

__all__ = ["Client", "DEFAULT_ADDRESS", "with_default_port"]
