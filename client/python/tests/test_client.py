"""The Python client against the real daemon (BIN_DIR/affordanced, seeded with the sample),
its answers compared with the C++ CLI's for the same files (BIN_DIR/affordance --json)."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
import classify as example  # noqa: E402
import grpc  # noqa: E402
from affordance_client import Client, with_default_port  # noqa: E402

BIN_DIR = os.environ["BIN_DIR"]
DATA = os.environ["TEST_DATA_DIR"]
OBJECT = os.path.join(DATA, "osd_sample", "learn9_obj1.pcd")
SCENE = os.path.join(DATA, "osd_scene", "learn0.pcd")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ClientAgainstDaemon(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        config = os.path.join(cls.dir.name, "affordanced.yaml")
        with open(config, "w") as f:
            f.write("seed_manifest: %s\nmetrics:\n  listen: ''\ncapture:\n  enabled: false\n"
                    % os.path.join(DATA, "osd_sample", "manifest.csv"))
        cls.address = "127.0.0.1:%d" % free_port()
        cls.log = open(os.path.join(cls.dir.name, "daemon.log"), "w")
        cls.daemon = subprocess.Popen(
            [os.path.join(BIN_DIR, "affordanced"), "--config", config, "--listen", cls.address,
             "--store", os.path.join(cls.dir.name, "kb.db")], stderr=cls.log)
        cls.client = Client(cls.address, timeout_s=30)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if cls.client.status().serving:
                    return
            except grpc.RpcError:
                pass
            if cls.daemon.poll() is not None:
                break
            time.sleep(0.1)
        raise RuntimeError("affordanced did not start serving")

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.daemon.terminate()
        cls.daemon.wait(30)
        cls.log.close()
        cls.dir.cleanup()

    def cli(self, *args):
        out = subprocess.run([os.path.join(BIN_DIR, "affordance"), "--server", self.address,
                              "--json", *args], capture_output=True, text=True, check=True)
        return json.loads(out.stdout)

    def test_classify_matches_the_cli(self):
        answer = self.client.classify_file(OBJECT)
        reference = self.cli("classify", OBJECT)["results"][0]
        self.assertEqual([l.label for l in answer.labels],
                         [l["label"] for l in reference["labels"]])
        self.assertEqual([n.id for n in answer.nearest], [n["id"] for n in reference["nearest"]])
        self.assertEqual(answer.labels[0].label, "box")  # the sample's ground truth

    def test_scene_matches_the_cli(self):
        scene = self.client.classify_scene_file(SCENE)
        reference = self.cli("classify", "--scene", SCENE)
        self.assertGreater(len(scene.objects), 0)
        self.assertEqual([o.points for o in scene.objects],
                         [o["point_count"] for o in reference["objects"]])
        self.assertEqual(scene.input_points, 640 * 480)

    def test_example_prints_both_answers(self):
        import contextlib
        import io
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            self.assertEqual(example.main([OBJECT, SCENE, "--server", self.address]), 0)
        self.assertIn("learn9_obj1.pcd: box", out.getvalue())
        self.assertIn("object(s)", out.getvalue())

    def test_errors_are_grpc_errors_with_the_daemons_code(self):
        with tempfile.NamedTemporaryFile(suffix=".pcd") as garbage:
            garbage.write(b"VERSION 0.7\nFIELDS x y z\nnonsense\n")
            garbage.flush()
            with self.assertRaises(grpc.RpcError) as caught:
                self.client.classify_file(garbage.name)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        with Client("127.0.0.1:%d" % free_port(), timeout_s=2) as nobody:
            with self.assertRaises(grpc.RpcError) as down:
                nobody.status()
        self.assertIn(down.exception.code(),
                      (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED))

    def test_default_port_rule_is_the_clis(self):
        self.assertEqual(with_default_port("robot.local"), "robot.local:50051")
        self.assertEqual(with_default_port("::1"), "[::1]:50051")
        self.assertEqual(with_default_port("h:7"), "h:7")
        self.assertEqual(with_default_port("unix:/run/a.sock"), "unix:/run/a.sock")


if __name__ == "__main__":
    unittest.main(verbosity=2)
