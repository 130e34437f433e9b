"""A thin, typed wrapper over the generated affordance.v1 stubs: files in, replies out."""
import os

import grpc
from affordance.v1 import affordance_pb2, affordance_pb2_grpc

DEFAULT_PORT = 50051
DEFAULT_ADDRESS = "127.0.0.1:%d" % DEFAULT_PORT


def with_default_port(address):
    """'host' -> 'host:50051' (the CLI's rule); 'host:port' and URIs with a scheme unchanged."""
    if not address:
        return DEFAULT_ADDRESS
    if address.startswith(("unix:", "unix-abstract:", "dns:", "ipv4:", "ipv6:")):
        return address
    if address.startswith("["):
        return address + ":%d" % DEFAULT_PORT if address.endswith("]") else address
    if address.count(":") > 1:
        return "[%s]:%d" % (address, DEFAULT_PORT)
    if ":" not in address:
        return "%s:%d" % (address, DEFAULT_PORT)
    return address + str(DEFAULT_PORT) if address.endswith(":") else address


class Client:
    """One channel to affordanced. `address` defaults to $AFFORDANCE_SERVER, else
    127.0.0.1:50051; `token` is sent as 'authorization: Bearer <token>'. Errors are raised as
    grpc.RpcError (its .code() is the daemon's status)."""

    def __init__(self, address=None, timeout_s=60.0, token=None):
        self.address = with_default_port(address or os.environ.get("AFFORDANCE_SERVER", ""))
        self.timeout_s = timeout_s
        self._metadata = (("authorization", "Bearer " + token),) if token else ()
        options = [("grpc.max_receive_message_length", -1),
                   ("grpc.max_send_message_length", -1)]
        self._channel = grpc.insecure_channel(self.address, options=options)
        self._stub = affordance_pb2_grpc.AffordanceStub(self._channel)

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, method, request):
        return method(request, timeout=self.timeout_s, metadata=self._metadata)

    @staticmethod
    def _cloud(path):
        with open(path, "rb") as f:
            return affordance_pb2.Cloud(file=f.read())

    def classify_file(self, path, k=0, similarity=""):
        """ClassifyResponse for one object's PCD or PLY file (ranked labels, neighbours)."""
        request = affordance_pb2.ClassifyRequest(
            cloud=self._cloud(path),
            options=affordance_pb2.ClassifyOptions(k=k, similarity=similarity))
        return self._call(self._stub.Classify, request)

    def classify_scene_file(self, path):
        """ClassifySceneResponse for a whole frame: the objects on the support plane."""
        request = affordance_pb2.ClassifySceneRequest(cloud=self._cloud(path))
        return self._call(self._stub.ClassifyScene, request)

    def teach_file(self, path, labels, force_store=False, name="", source=""):
        request = affordance_pb2.TeachRequest(cloud=self._cloud(path), labels=list(labels),
                                              force_store=force_store, name=name, source=source)
        return self._call(self._stub.Teach, request)

    def status(self):
        return self._call(self._stub.GetStatus, affordance_pb2.GetStatusRequest())
