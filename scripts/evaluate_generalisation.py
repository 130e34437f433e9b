#!/usr/bin/env python3
"""Prints docs/EVALUATION.md's section "Crops, views and sensors" from the JSON documents that
scripts/evaluate wrote into OUT (crops.json, sensors*.json). Usage: evaluate_generalisation.py OUT"""
import json
import os
import sys

out = sys.argv[1]


def load(name):
    path = os.path.join(out, name + ".json")
    return json.load(open(path)) if os.path.exists(path) else None


crops = load("crops")
crops_validation = load("crops_validation")
sensors = [(n, t, load(n)) for n, t in (
    ("sensors", "30 deg aside, 1 cm VoxelGrid"),
    ("sensors_60", "60 deg aside, 1 cm VoxelGrid"),
    ("sensors_raw", "30 deg aside, no downsampling (ablation)"))]
sensors = [(n, t, d) for n, t, d in sensors if d]
if crops or sensors:
    print("## Crops, views and sensors\n")
if crops:
    rows = {(r["queried"], r["isolation"]): r for r in crops["rows"]}
    print("### Crops from a detector\n")
    print("`affordance eval --crops ../shared/data/osd/learn/index.csv --cv 5`. For each of the %d "
          "labelled objects of the %d learn frames, the crop is every valid point of the raw frame "
          "inside the object's ground-truth box grown by %.0f mm (the object, the table and bits of "
          "neighbours); the learner (default configuration) is taught the clean cut-outs of the "
          "other frames (%d folds split by frame) and asked the crops. The clean cut-outs of the "
          "same folds are the reference. Learn frames only: the isolation parameters were chosen "
          "on these same frames (no held-out labelled crops exist), so this is a tuning figure.\n"
          % (crops["objects"], crops["frames"], 1000 * crops["margin_m"], crops["folds"]))
    print("| asked | isolation off | isolation on |\n|---|---:|---:|")
    for q in ("clean", "crop"):
        print("| %s | %s | %s |" % (q, *("%.1f%% (%d/%d)" % (
            100 * rows[(q, i)]["accuracy"], rows[(q, i)]["correct"], rows[(q, i)]["n"])
            for i in (False, True))))
    print("\nWhat isolation keeps of each crop (1 cm voxels; ground truth = the label of the "
          "nearest raw point). The validation column (25 held-out mOSD frames, every object, "
          "`affordance eval --crop-frames ../shared/data/osd/validation/frames.csv`) measures "
          "isolation on frames the tuning never saw; they carry no shape labels, so they give no "
          "accuracy.\n")
    cols = [("learn (96 labelled objects)", crops)]
    if crops_validation:
        cols.append(("validation (%d objects)" % crops_validation["crops"], crops_validation))
    print("| measure | " + " | ".join(t for t, _ in cols) + " |\n|---|" + "---:|" * len(cols))
    for key, label, fmt in (
            ("crop_precision", "object's share of the crop (mean)", "%.3f"),
            ("crop_points", "points per crop (mean)", "%.0f"),
            ("object_points", "of them the object's (mean)", "%.0f"),
            ("kept_points", "kept as the object (mean)", "%.0f"),
            ("precision", "precision: kept points that are the object's (mean)", "%.3f"),
            ("recall", "recall: object points kept (mean)", "%.3f"),
            ("planes_removed", "background planes removed (mean)", "%.2f"),
            ("clean_kept_fraction", "share of a clean cut-out kept (mean)", "%.3f"),
            ("clean_kept_all", "clean cut-outs left whole", "%d"),
            ("isolate_ms_p50", "isolation p50 (ms)", "%.2f")):
        print("| %s | " % label + " | ".join(
            (fmt % d[key]) if key in d else "-" for _, d in cols) + " |")
    print()
if sensors:
    print("### Other views and other sensors (SYNTHETIC views of real objects)\n")
    first = sensors[0][2]
    print("`affordance eval --sensors --train ../shared/data/osd/learn/labeled.csv --cv 5 "
          "[--view-angle 60] [--voxel 0]`: taught with the whole objects, asked with one view of "
          "each held-out object from a viewpoint turned about the vertical through the object "
          "(hidden points removed by a z-buffer sized from the point spacing), undisturbed, with "
          "the Kinect noise model (axial sigma 1.2 mm + 1.9 mm (r - 0.4 m)^2 along the ray, "
          "disparity quantised to 1/8 px, returns missing from 60 to 85 degrees incidence), at "
          "half and at double density. The views and their disturbance are SYNTHETIC; the points "
          "are real Kinect points. Learn objects (96), stratified 5-fold CV, seed 1; nothing was "
          "tuned on these runs. The `full` row asks the whole held-out objects (the reference); "
          "each condition is judged against the undisturbed `view` row.\n")
    print("| asked | " + " | ".join(t for _, t, _ in sensors) + " |")
    print("|---|" + "---:|" * len(sensors))
    print("| share of the points the view keeps | " + " | ".join(
        "%.2f" % d["view_share"] for _, _, d in sensors) + " |")
    print("| share of the view the Kinect model keeps | " + " | ".join(
        "%.2f" % d["kinect_share"] for _, _, d in sensors) + " |")
    for i, row in enumerate(first["rows"]):
        print("| %s | " % row["queried"] + " | ".join(
            "%.1f%%" % (100 * d["rows"][i]["accuracy"]) for _, _, d in sensors) + " |")
    print()
