#!/usr/bin/env python3
"""Prints docs/EVALUATION.md's section "Crops, views and sensors" from the JSON documents that
scripts/evaluate wrote into OUT (crops*.json, sensors*.json; absent ones are left out). Usage: evaluate_generalisation.py OUT"""
import json
import os
import sys

out = sys.argv[1]


def load(name):
    path = os.path.join(out, name + ".json")
    return json.load(open(path)) if os.path.exists(path) else None


crops = load("crops")
crops_validation = load("crops_validation")
crops_centred = load("crops_centred")
crops_closed = load("crops_closed")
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
    cells = lambda r: "%.1f%% (%d/%d)" % (100 * r["accuracy"], r["correct"], r["n"])
    centred = {r["queried"]: r for r in crops_centred["rows"] if r["isolation"]} \
        if crops_centred else {}
    print("| asked | isolation off | isolation on (largest cluster, the default) |"
          + (" isolation on, cluster nearest the crop centre |" if centred else ""))
    print("|---|---:|---:|" + ("---:|" if centred else ""))
    for q in ("clean", "crop"):
        print("| %s | %s | %s |" % (q, cells(rows[(q, False)]), cells(rows[(q, True)]))
              + (" %s |" % cells(centred[q]) if centred else ""))
    closed = {(r["queried"], r["isolation"]): r for r in crops_closed["rows"]} \
        if crops_closed else {}
    if closed:
        for q in ("clean", "crop"):
            print("| %s, open set off (`--no-open-set`) | %s | %s |" % (
                q, cells(closed[(q, False)]), cells(closed[(q, True)])) + (" |" if centred else ""))
    print("\nThe rows without a note are the daemon's defaults, open set on: an `unknown` answer "
          "counts as wrong. Wrong answers of the default rows: %s." % (
              ", ".join(crops.get("wrong", [])) or "none"))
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
if crops:
    print("**How isolation works** (core/pipeline/object_isolation.h, `pipeline.isolation` in "
          "config/affordanced.yaml; on by default, after the 1 cm VoxelGrid). RANSAC planes "
          "(up to 3 candidates) are tested: a plane is background (the table, a wall) only if it "
          "reaches 1.5 cm beyond the footprint of the object it would leave on 3 of that "
          "footprint's 4 sides, with at least 5% of its inliers on each, and that object holds at "
          "least 0.35 times the plane's points; a face of the object lies within the object's own "
          "footprint, so a clean cut-out keeps its faces (`interior_surround_sides: 2` would accept "
          "2 sides when the object left lies inside the crop's border; off, see below). At most "
          "one plane is removed (2 for a "
          "wall behind), with everything beyond it. Then the pieces (2 cm Euclidean clusters, "
          "each at least 10% of the rest) that the crop's border does not cut are kept: pieces "
          "that reach none of the faces of the crop's bounding box (within 1 cm) that the removed "
          "plane reaches (core/pipeline/crop_border.h, `keep_interior`): a detector's box holds "
          "its object whole, so what the box sliced through is the surroundings, and an object an "
          "occluder cut in pieces keeps them all. When no piece is inside, the largest cluster is "
          "kept. Classify answers `object_points` (the CLI prints `points N -> M, object K`).\n")
    if "crop_outcomes" in crops:
        wrong = [c for c in crops["crop_outcomes"] if not c["right"]]
        kinds = (("the table left in (no plane removed)",
                  lambda c: c["planes_removed"] == 0 and c["support"] > 0.05),
                 ("a neighbour kept instead of the object (precision < 0.05)",
                  lambda c: c["precision"] < 0.05),
                 ("the object cut (precision >= 0.95, recall < 0.9)",
                  lambda c: c["precision"] >= 0.95 and c["recall"] < 0.9),
                 ("neighbours' bits kept with the object (precision < 0.95)",
                  lambda c: c["precision"] < 0.95),
                 ("isolated well (precision >= 0.95, recall >= 0.9)", lambda c: True))
        counts, left = [], list(wrong)
        for name, test in kinds:
            hit = [c for c in left if test(c)]
            left = [c for c in left if not test(c)]
            if hit:
                counts.append("%s: %d (%d unknown, novelty ratios %s)" % (
                    name, len(hit), sum(c["rejected"] for c in hit),
                    ", ".join("%.2f" % c["novelty_ratio"] for c in hit
                              if c["novelty_ratio"] is not None)))
        print("**The wrong crops** (`eval --crops --json` lists every crop: points kept, planes "
              "removed, precision, recall, the support's share of what was kept, the novelty "
              "ratio: nearest similarity over the novelty threshold, below 1 answers `unknown`). "
              "Of the %d wrong crops of the default row: %s.\n" % (len(wrong), "; ".join(counts)))
        tune = load("open_set_tune")
        foreign = [o for o in tune["outcomes"] if o["foreign"]] if tune else []
        if foreign:
            rejected = [c["novelty_ratio"] for c in wrong if c["rejected"]]
            steps = []
            for f in (0.9, 0.8, 0.7, 0.6):
                steps.append("%.1f: %d crops answered, %d of %d foreign objects let through" % (
                    f, sum(r >= f for r in rejected),
                    sum(o["novelty_ratio"] >= f and o["agreement"] >= 0.5 for o in foreign),
                    len(foreign)))
            print("**Why not a looser threshold for crops.** Lowering the novelty threshold to a "
                  "factor of it (a bound only crops would be held to) answers crops the open set "
                  "now rejects, but the tuning foreign objects of the Open set section (clean "
                  "ones; docs/eval/open_set_tune.json) sit at the same novelty ratios: %s. A "
                  "foreign object cropped from a table would have to be rejected below that "
                  "bound too.\n" % "; ".join(steps))
    print("**Choices measured while tuning** (learn crops, same folds; clean / crop accuracy; "
          "each step keeps the ones before). A first rule (a plane is background if it has a hole "
          "where the crop's centre projects onto it) removed box faces: 93.8% / 87.5%. The "
          "footprint rule, any number of planes removed: 99.0% / 94.8%. At most one plane: "
          "97.9% / 94.8% (2 sides instead of 3: 97.9% / 92.7%). Clustering only when a plane was "
          "removed (an object an occluder cut in two stays whole): 99.0% / 93.8% keeping the "
          "cluster nearest the crop centre, 97.9% / 95.8% keeping the largest. The 5%-of-inliers-"
          "per-side and 0.35 object-to-plane guards: 100.0% / 95.8% (nearest), 100.0% / 96.9% "
          "(largest, the default). All chosen on the figures of the table above, with the open set "
          "off (it came later): tuning figures. With the open set on (2026-12-17, same command): "
          "the largest cluster alone, 95.8% / 78.1% (75/96); keeping the pieces the crop's border "
          "does not cut (`keep_interior`, the default), clean unchanged (92/96, 95 left whole), "
          "crops 80/96; the same pieces also as the footprint of the plane test, crops 83/96 but "
          "2 more clean cut-outs lose points (93 left whole) and 2 crops lose their table removal "
          "(not kept); 2 sides enough when the object left lies inside the border "
          "(`interior_surround_sides: 2`): clean 94/96 (91 left whole, 0.978 of a cut-out kept on "
          "average), crops 83/96, but on every third frame (the ctest regression) clean falls "
          "below isolation off (32/35 against 33/35), and on the Open set section's foreign "
          "objects, whose faces it takes off too, rejected_foreign falls to 0.766 (tuning) and "
          "0.887 (held out, run once with it; accuracy_known 0.979): off by default; 2 sides enough everywhere: crops 90/96, clean "
          "92/96, but only 84 clean cut-outs left whole (0.937 kept; not kept: taught objects "
          "would lose faces); a 1.5 cm plane distance: crops 67/96. With the familiar-surface test of the Open set section (`--surface-test`, "
          "off by default: it lets held-out curved foreign objects through), crops 86/96 and "
          "clean 93/96.\n")
    crop_on, clean_on = rows[("crop", True)], rows[("clean", True)]
    goal = lambda r: "met" if r["accuracy"] >= 0.95 else "not met"
    within = lambda a, b: "met" if b["accuracy"] - a["accuracy"] <= 0.02 else \
        "not met, %.1f points short" % (100 * (b["accuracy"] - a["accuracy"] - 0.02))
    print("**Goals** (learn frames: tuning figures). Crop accuracy >= 0.95 with the defaults "
          "(open set on): %.1f%%, %s. Within 2 points of the clean cut-outs of the same split "
          "(%.1f%%): %s." % (100 * crop_on["accuracy"], goal(crop_on), 100 * clean_on["accuracy"],
                             within(crop_on, clean_on)), end="")
    if closed:
        crop_c, clean_c = closed[("crop", True)], closed[("clean", True)]
        print(" With the open set off: %.1f%% (%s), against %.1f%% clean (%s)." % (
            100 * crop_c["accuracy"], goal(crop_c), 100 * clean_c["accuracy"],
            within(crop_c, clean_c)), end="")
    print(" Every crop answered `unknown` is one isolation left unlike a clean object (the "
          "table, a neighbour, or a part of the object only, above): the novelty test is right "
          "that it looks unlike what was taught, so what is left is isolation, not the threshold "
          "(a threshold low enough for them answers as many foreign objects). On the held-out "
          "validation frames isolation keeps crops %.0f%% pure (from %.0f%%): crowded scenes, "
          "where neighbours touch the object, are where it falls short.\n" % (
              100 * (crops_validation or crops)["precision"],
              100 * (crops_validation or crops)["crop_precision"]))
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
    print("\n**Goal** (each condition within 3 points of the undisturbed view). With the 1 cm "
          "VoxelGrid: met at 30 degrees (worst 1.0 point, Kinect noise and double density) and at "
          "60 degrees (worst 2.1 points). The VoxelGrid is what normalises density: without it "
          "(ablation column) double density costs 7.3 points and Kinect noise 2.1. Not measured: "
          "scales from the point spacing instead of fixed counts (with the VoxelGrid the counts "
          "are per voxel already), oriented-box extents as an explicit feature (the descriptor "
          "already carries absolute extent), and teaching on fused two-view objects (taught here "
          "with the whole single-view objects). Furniture from the virtual sensor of the mesh "
          "issue is not part of this table.\n")
