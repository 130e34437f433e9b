# affordanced configuration (YAML). Every key is optional: an absent key keeps the default shown
# here. Unknown keys are errors. Relative paths are relative to this file's directory.
# Command-line flags override: --listen, --store, --seed-manifest, --log-level.
# Check a file with: affordanced --config FILE --check-config

listen: 127.0.0.1:50051     # HOST:PORT; loopback only by default (no authentication)
store: /var/lib/affordance/knowledge.db   # SQLite knowledge base (created when missing)
# Taught (force_store) when the knowledge base is empty, before the daemon reports SERVING.
# CSV with header "file,label"; several labels as "a;b"; paths relative to the manifest.
seed_manifest: ../tests/data/osd_sample/manifest.csv
server_threads: 8           # gRPC sync server thread cap
log_level: info             # trace | debug | info | warn | error | critical | off

limits:
  max_cloud_bytes: 67108864   # 64 MiB per upload (a 640x480 ascii XYZRGB frame is ~15 MB)
  max_points: 5000000         # decoded WIDTH*HEIGHT
  max_concurrent_requests: 8  # calls in flight beyond this get RESOURCE_EXHAUSTED
  max_labels: 16              # per Teach
  max_label_length: 64        # bytes, characters [A-Za-z0-9_.:-]
  shutdown_grace_s: 5         # SIGTERM: time in-flight calls get before they are cancelled

pipeline:
  preprocess:                 # Section 5.1
    voxel_leaf_m: 0.01        # the study's 1 cm VoxelGrid; 0 disables
    remove_outliers: false    # statistical outlier removal
    outlier_neighbours: 16
    outlier_stddev: 2.0
    # crop: {min_m: [-1, -1, 0], max_m: [1, 1, 2]}   # keep only points inside
    max_abs_coordinate_m: 100.0
    max_extent_m: 50.0
    min_points: 10
    max_points: 5000000
  primgeom:                   # Section 4.2.2
    preset: default           # default | study (2 cm / 300 points, one primitive per cluster,
                              # most inliers win); the keys below override the preset
    cluster_tolerance_m: 0.02
    min_cluster_points: 100   # the study's 300 drops small objects at 1 cm voxels
    max_cluster_points: 1000000
    max_primitives_per_cluster: 3
    min_primitive_points: 50
    ransac_iterations: 200
    distance_threshold_m: 0.01
    normal_distance_weight: 0.1
    plane_uses_normals: true
    sphere_uses_normals: true
    normal_neighbours: 10
    random_seed: 42
    ransac_preview_points: 256  # hypotheses scored on this many points first (0 = all)
    max_plane_area_m2: 5.5    # the study's sanity limits
    max_radius_m: 4.0
    max_cone_volume_m3: 19.0
    simpler_model_margin: 0.15  # a more complex type must explain this fraction more points
    reject_implausible_shapes: true
    max_radius_to_extent: 1.0
    min_cone_half_angle_rad: 0.0873   # 5 degrees
    max_cone_half_angle_rad: 1.3963   # 80 degrees
    max_apex_to_extent: 2.0
  descriptor:
    pair_samples: 20000
    random_seed: 7

learner:                      # Section 3.1
  learner: knn                # ib1 | ib2 | ib3 | knn
  similarity: cascade         # icp | primgeom-count | primgeom-types | primgeom-heuristic |
                              # descriptor | cascade (descriptor shortlist, then rerank)
  rerank: icp                 # cascade: the exact similarity applied to the shortlist
  shortlist: 16
  fuse_descriptor: true       # cascade: similarity = descriptor x rerank (false: rerank only)
  k: 1
  distance_weighted: true
  ib3_accept_z: 1.645
  ib3_drop_z: 1.15
  random_seed: 1
  threads: 1                  # similarities over the knowledge base in parallel
  similarity_config:
    icp:                      # Section 4.2.1
      max_iterations: 50
      max_correspondence_distance_m: 0.05
      transformation_epsilon: 0.000001
      inlier_distance_m: 0.01
      principal_axes_start: true
      max_source_points: 2000
    icp_error_scale_m: 0.01
    optimal_pairing: false    # primgeom-heuristic: eq. 4.6 exactly instead of greedy eq. 4.7
    descriptor_scale: 1.0
