#!/usr/bin/env python3
"""Classifies an object cloud and a whole scene with affordanced.

    PYTHONPATH=build/python:client/python python3 client/python/examples/classify.py \
        tests/data/osd_sample/learn9_obj1.pcd tests/data/osd_scene/learn0.pcd

--server HOST[:PORT] (else $AFFORDANCE_SERVER, else 127.0.0.1:50051).
"""
import argparse
import sys

import grpc
from affordance_client import Client


def describe_object(answer):
    best = answer.labels[0] if answer.labels else None
    return {"label": best.label if best else None, "score": best.score if best else 0.0,
            "nearest": [n.id for n in answer.nearest]}


def describe_scene(answer):
    return [{"labels": [l.label for l in o.labels[:1]], "points": o.points,
             "centroid": list(o.centroid)} for o in answer.objects]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("object", help="PCD or PLY file of one object")
    parser.add_argument("scene", help="PCD file of a whole frame (objects on a support plane)")
    parser.add_argument("--server", default=None)
    args = parser.parse_args(argv)
    try:
        with Client(args.server) as client:
            obj = describe_object(client.classify_file(args.object))
            print("%s: %s (%.3f), nearest %s" % (args.object, obj["label"], obj["score"],
                                                obj["nearest"]))
            scene = client.classify_scene_file(args.scene)
            print("%s: %d object(s)" % (args.scene, len(scene.objects)))
            for k, o in enumerate(describe_scene(scene)):
                print("  #%d %s, %d points at (%.3f, %.3f, %.3f) m" %
                      (k, "+".join(o["labels"]) or "?", o["points"], *o["centroid"]))
    except grpc.RpcError as error:
        print("classify.py: %s: %s" % (error.code().name, error.details()), file=sys.stderr)
        return 4 if error.code() == grpc.StatusCode.UNAVAILABLE else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
