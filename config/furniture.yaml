# Furniture profile for affordanced: only the keys that differ from the defaults (every absent key
# keeps its default, see config/affordanced.yaml). Chosen on the furniture LEARN rooms
# (docs/EVALUATION.md "Furniture across sensors (SYNTHETIC)"). The defaults apply these keys to
# clouds of furniture size only (pipeline.large_objects); this file applies them to every cloud,
# for a robot that sees only furniture. Teach with context: the pieces' box crops as organized
# image patches, cut as the asked crops are (the surface split serves only then).
pipeline:
  preprocess:
    voxel_leaf_m: 0.02        # one point per occupied voxel for the Kinect and the ToF camera
  descriptor:
    absolute_size: false      # a box crop's extents are its box's, not the piece's
  isolation:
    max_background_planes: 2  # the floor and the wall behind the piece
    surfaces:
      enabled: true           # organized crops: the surfaces that leave the box are dropped
