# affordanced configuration (YAML). Every key is optional: an absent key keeps the default shown
# here. Unknown keys are errors. Relative paths are relative to this file's directory.
# Command-line flags override: --listen, --store, --seed-manifest, --log-level.
# Check a file with: affordanced --config FILE --check-config

listen: 127.0.0.1:50051     # HOST:PORT; loopback only by default (no authentication)
store: /var/lib/affordance/knowledge.db   # SQLite knowledge base (created when missing)
# Taught (force_store) when the knowledge base is empty, before the daemon reports SERVING.
# CSV with header "file,label"; several labels as "a;b"; paths relative to the manifest.
seed_manifest: ../tests/data/osd_sample/manifest.csv
server_threads: 8           # gRPC thread cap; at least max_concurrent_requests + 16 is used
backup_directory: ''        # Backup RPCs write here only, names chosen by the daemon ('' = backups/ beside the store)
log_level: info             # trace | debug | info | warn | error | critical | off

limits:
  max_cloud_bytes: 67108864   # 64 MiB per upload (a 640x480 ascii XYZRGB frame is ~15 MB)
  max_points: 5000000         # decoded WIDTH*HEIGHT
  max_concurrent_requests: 8  # calls in flight beyond this get RESOURCE_EXHAUSTED
  max_labels: 16              # per Teach
  max_label_length: 64        # bytes, characters [A-Za-z0-9_.:-]
  shutdown_grace_s: 5         # SIGTERM: time in-flight calls get before they are cancelled
  max_concurrent_per_peer: 0  # admitted calls per client host (0 = no per-peer limit)
  # The plaintext listener is the daemon's own (it survives descriptor exhaustion): at most
  # max_connections open (0 = the descriptor limit less a reserve of 64); at the cap the idlest
  # connection is closed to make room, or the newcomer when all are busy.
  max_connections: 0
  connection_silent_timeout_ms: 10000  # a connection that sends nothing this long is closed
  connection_idle_ms: 300000           # gRPC closes a connection with no call this long

# Tokens are read from files only, never from the command line. Empty: systemd's
# $CREDENTIALS_DIRECTORY/write_token and read_token (LoadCredential=) when present; none at all
# leaves the service open (keep `listen` on loopback then). Clients send
# `authorization: Bearer <token>`; the write token also grants read. SIGHUP re-reads the files.
security:
  write_token_file: ''        # Teach, Forget, Backup and other mutating/admin calls
  read_token_file: ''         # Classify*, ListInstances, GetInstance, GetStatus
  tls_cert_file: ''           # PEM certificate chain; empty = plaintext gRPC
  tls_key_file: ''            # PEM private key
  tls_client_ca_file: ''      # PEM CA for mutual TLS (clients must present a certificate)
  # The role table: what each token grants. read = classify uploads, list, get, status;
  # write = teach, forget, backup; capture = anything that reads the Kinect (Classify or
  # ClassifyScene from the Kinect, Capture). The read token must grant read, the write token
  # read and write.
  read_token_rights: [read]
  write_token_rights: [read, write, capture]

metrics:
  listen: 127.0.0.1:9464      # Prometheus text format at http://HOST:PORT/metrics; '' disables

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
    absolute_size: true       # false: shape alone, no absolute extents (furniture box crops)
  isolation:                  # the object cut out of a crop before it is described
    enabled: true             # false: the whole cloud is the object
    max_planes: 3             # RANSAC plane candidates examined
    max_background_planes: 1  # removed at most (2: a table and a wall behind the object)
    plane_distance_m: 0.012
    plane_iterations: 200
    min_plane_fraction: 0.05  # a candidate holds at least this share of the points
    # A candidate is background (support, wall) when it reaches surround_margin_m beyond the
    # footprint of the object it would leave (its box between the footprint_quantile quantiles)
    # with min_side_share of its inliers on min_surround_sides of 4 sides, and that object has
    # at least min_object_to_plane times the plane's points; otherwise it is a face and stays.
    footprint_quantile: 0.02
    surround_margin_m: 0.015
    min_side_share: 0.05
    min_surround_sides: 3
    interior_surround_sides: 0 # >0: sides enough when what it leaves lies inside the border
    sensor_side_surround_sides: 0 # >0: sides enough when the object lies between it and the sensor
    min_object_to_plane: 0.35
    drop_beyond_plane: true   # also drop what lies behind / below a removed plane
    cluster_tolerance_m: 0.02 # then one Euclidean cluster is kept (only if a plane went)
    pick: largest             # largest | centred (nearest the crop's centre)
    min_cluster_fraction: 0.1 # centred: clusters below this share of the rest are ignored
    keep_interior: true       # after a plane went: keep every piece the crop's border does not
    border_margin_m: 0.01     #   cut (within this of a face the removed plane reaches), if any
    min_object_points: 30     # fewer left: the cloud is kept whole
    random_seed: 42
    surfaces:                 # an organized crop (its image patch) split into smooth surfaces
      enabled: false          # first; the surfaces that leave the box are dropped
      normal_window_px: 4     # normals from the pixels this far to either side
      max_normal_angle_deg: 20
      jump_sigmas: 3          # depth edge: a jump of this many sigmas (sigma = a z^2)
      axial_sigma_at_1m_m: 0.0015
      border_px: 1            # a surface this close to the patch's edge leaves the box
      box_margin_m: 0         # >0: the crop is a detector's box grown by this; what is kept
                              #   outside that box (camera x, y) is dropped too
      min_object_points: 30   # fewer kept: every valid pixel is kept
  # A cloud whose largest extent (5th-95th percentile along its principal axes) reaches
  # min_extent_m is furniture (a drawer, a door, a bed or its box crop; table-top objects and
  # their crops stay below it) and is described with these values instead of the keys above;
  # chosen on synthetic furniture rooms (docs/eval/furniture.md). Taught and asked clouds alike.
  large_objects:
    enabled: true
    min_extent_m: 0.40
    voxel_leaf_m: 0.02        # preprocess.voxel_leaf_m
    max_background_planes: 2  # isolation.max_background_planes: the floor and the wall
    absolute_size: true       # descriptor.absolute_size (kept: chosen on the learn rooms)
    surface_split: true       # isolation.surfaces.enabled (organized crops only)
    crop_box_margin_m: 0      # isolation.surfaces.box_margin_m (the crop box prior)

learner:                      # Section 3.1
  learner: knn                # ib1 | ib2 | ib3 | knn
  similarity: cascade         # icp | primgeom-count | primgeom-types | primgeom-heuristic |
                              # descriptor | cascade (descriptor shortlist, then rerank)
  rerank: primgeom-heuristic  # cascade: the exact similarity applied to the shortlist
  shortlist: 16
  fuse_descriptor: true       # cascade: similarity = descriptor x rerank (false: rerank only)
  k: 3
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
    size_weighted_pairing: true   # primgeom-heuristic: pair scores weighted by cluster size
    primgeom_match_distance_m: 0.02   # eq. 4.5: farther points count as spatially different
    descriptor_scale: 1.0

scene:                        # ClassifyScene: a whole frame -> the objects on the support plane
  max_depth_m: 2.0            # points farther along the optical axis are background
  voxel_size_m: 0.005         # leaf for plane search and clustering; 0 = none
  support:                    # the dominant plane (table), RANSAC on voxel centroids
    distance_m: 0.012         # inlier distance
    iterations: 300
    min_fraction: 0.10        # of the valid voxels; below it there is no support plane
    up_hint: [0, 0, 0]        # non-zero: the support's normal must be near it, e.g. [0, -1, 0]
    max_tilt_deg: 60.0
    max_candidates: 3
    min_height_m: 0.015       # height band above the support that holds objects
    max_height_m: 0.50
    restrict_to_hull: true    # only what stands over the support's convex hull
    hull_margin_m: 0.02
  clustering:
    tolerance_m: 0.012        # Euclidean neighbour distance between voxel centroids
    max_colour_distance: 0.0  # > 0: neighbours must have similar colour (0..255 RGB distance)
    split_concave: true       # cut clusters at concave junctions (touching, stacked objects)
    normal_radius_m: 0.015
    smooth_angle_deg: 8.0
    curvature_threshold: 0.04
    concave_angle_deg: 10.0
    junction_strip_hops: 2
    min_segment_voxels: 30
    depth_edge_sigmas: 4.0    # voxels across an image depth jump > 4 Kinect sigmas are not linked
    depth_edge_fraction: 0.5  # ... when more than this share of their pixel pairs jump
    absorb_by_colour: true    # pieces under min_segment_voxels join a neighbour of their colour
    junction_colour_distance: 15.0  # patch junctions whose colours differ more are cut (0 = off)
    junction_chromaticity: true     # ... compared as chromaticity (255 rgb / (r + g + b))
    junction_colour_convex_deg: 45.0  # colour edges at convex creases sharper than this are kept
  occlusion:                  # re-join parts of an object cut by an occluder (organized clouds)
    merge: true
    occluder_margin_m: 0.02
    depth_step_m: 0.02
    depth_slope: 0.5
    max_gap_pixels: 120
    min_votes: 12
    max_bend_deg: 25.0        # a surface must run on straight across the occluder (0 = off)
    support_tolerance_m: 0.0  # > 0: segments in a support contact are not joined (0 = off)
  containment:                # the inside of an open container joined to its outside
    merge: true
    fraction: 0.7             # share of the smaller segment within the larger one's footprint
    margin_m: 0.02            # footprint and top allowance
    support_tolerance_m: 0.01 # segments resting on one another are not joined (0 = off)
    max_bulge: 0.2            # what bulges towards the sensor more (a ball in a bowl) stays apart
  rim:                        # a round container's inside and outside joined across their rim
    merge: true
    min_coverage_deg: 210.0   # the two top bands go round one circle over at least this
  reproject_unorganized: true # a Kinect frame without its image layout is put back on its pixels
  min_object_points: 300      # full-resolution input points per object
  max_object_points: 200000
  random_seed: 42

fusion:                       # Classify/Teach with `views`: several views of one object, fused
  max_views: 8                # per request, the first included
  registration_leaf_m: 0.01   # views are aligned on copies downsampled to this leaf
  merge_leaf_m: 0.003         # fused points merged per voxel (overlaps average out); 0 = keep all
  min_overlap: 0.3            # share of an aligned view within inlier_distance_m of the others;
  inlier_distance_m: 0.01     #   below it the request is refused (INVALID_ARGUMENT)

capture:                      # the daemon's Kinect v1 (libfreenect), opened on first use
  enabled: true               # false: Kinect requests get FAILED_PRECONDITION, USB untouched
  device_index: 0
  with_rgb: true              # also stream colour (captured PCDs carry rgb)
  frames: 1                   # frames averaged per capture (requests may ask for more)
  max_frames: 30
  frame_timeout_ms: 2000      # per frame; then UNAVAILABLE (the next call reopens the device)
  max_wait_ms: 10000          # waiting for another capture to finish; then RESOURCE_EXHAUSTED
  min_valid_fraction: 0.5     # averaging: a pixel needs a reading in this share of the frames
  intrinsics:                 # depth camera pinhole model (pixels, 640x480)
    fx: 575.8
    fy: 575.8
    cx: 319.5
    cy: 239.5

open_set:                     # `unknown` answers (docs/EVALUATION.md "Open set" for the figures)
  enabled: true               # false: always answer a label (confidence is still given)
  novelty_neighbours: 3       # similarity = mean over this many nearest instances (1..5)
  novelty_quantile: 0.03      # unknown below novelty_factor x this quantile of the base's own
  novelty_factor: 1.0         #   leave-one-out similarities
  per_label_scale: false      # true: that quantile among the instances answered the same labels
  min_agreement: 0.5          # unknown when the best label holds less of the vote
  min_confidence: 0.0         # unknown below this calibrated confidence (0: never)
  novel_weight: 0.0           # confidence fit: weight of the leave-label-out probes
  novelty_gate_slope: 16.0    # confidence x 1 / (1 + exp(-slope (u - centre))) (0: no gate),
  novelty_gate_centre: 0.05   #   u = log novelty ratio / log(base median / novelty threshold)
  surface_test: false         # true: too far, but surfaces as familiar as the base's: answered
  surface_quantile: 0.90      #   familiar: nearest surface within this quantile of the base's
review:                       # uncertain answers kept for an operator (affordance review)
  enabled: true               # false: keep none
  max_entries: 50             # the oldest goes first beyond either bound
  max_bytes: 16777216         # encoded clouds and answers together
  confidence_below: 0.5       # kept: answered unknown, or calibrated confidence below this

postgresql:                   # a PostgreSQL store (store: postgresql://...); SQLite ignores it
  statement_timeout_ms: 30000 # each statement is cancelled after this long (0: never)
  max_connections: 4          # this daemon's connections at most (1..100); callers wait for one
  connect_timeout_s: 10       # unless the URI sets connect_timeout
