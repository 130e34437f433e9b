#pragma once
// The subcommands of `affordance`. Each returns the process exit code (connection.h) and prints
// a human-readable table, or JSON with --json.
#include <cstdint>
#include <string>
#include <vector>

#include "client/connection.h"

namespace affordance::client {

struct ClassifyOptions {
  std::vector<std::string> files;
  std::string similarity;  // empty = the daemon's
  int k = 0;               // 0 = the daemon's
  bool kinect = false;     // classify a frame the daemon captures instead of files
  int frames = 0;          // Kinect: frames averaged, 0 = the daemon's
  bool scene = false;      // the input is a whole scene: segment, then classify every object
  std::string render;      // scene: also draw the segmented scene here (.png, .svg or .pdf)
  std::vector<std::string> views;  // further views of the one FILE, fused by the daemon
  bool profile = false;            // scene: also print the reply's per-stage profile
};
// Why the inputs of `classify` cannot be used (no input, FILE and --kinect, stdin twice, ...),
// or "" when they can; a usage error.
std::string CheckClassifyInputs(const ClassifyOptions& options);
// {"results":[{"file":F,"labels":[{"label":L,"score":S}],"nearest":[{"id":I,"labels":[..],
//  "similarity":X}], ...}]}; a failing file has "error":{"code":C,"message":M} instead.
// Exit code: 0 when every file was classified, else that of the first failure.
int RunClassify(const GlobalOptions& global, const ClassifyOptions& options);
// classify --scene (one FILE, or --kinect): {"file":F,"objects":[{"labels":[{"label","score"}],
//  "predicted":[..],"nearest":[..],"centroid":[x,y,z],"box":{"centre","axes","extents_m"},
//  "point_count":N,"index_count":N,...}],"support":{..},"timing_ms":{..}} (docs/CLI.md). With
// --render the picture is drawn here (drawing::DrawScenePicture) from the reply and the cloud
// (the file, or for --kinect the cloud the daemon returns).
int RunClassifyScene(const GlobalOptions& global, const ClassifyOptions& options);

struct CaptureOptions {
  std::string out;  // PCD file written (binary, organized)
  int frames = 0;   // averaged; 0 = the daemon's
  bool scene = false;
};
// {"file":F,"width":W,"height":H,"valid_points":N,"frames":K,"capture_ms":T}
int RunCapture(const GlobalOptions& global, const CaptureOptions& options);

struct RecordOptions {
  std::string directory;  // created; frame_NNNN.pcd + manifest.csv (columns file,...)
  int count = 1;          // frames recorded
  int average = 0;        // Kinect frames averaged into each recorded frame; 0 = the daemon's
  double interval_s = 0;  // pause between recorded frames
};
int RunRecord(const GlobalOptions& global, const RecordOptions& options);

struct TeachOptions {
  std::string file;
  std::vector<std::string> labels;
  bool force_store = false;
  std::string name, source, note;
  std::vector<std::string> views;  // further views of the same object, fused by the daemon
  // A mesh file (mesh::IsMeshFile) is rendered by the virtual Kinect; each view is taught.
  int mesh_views = 12;
  float mesh_scale = 1.f;
  bool mesh_y_up = false;
};
int RunTeach(const GlobalOptions& global, const TeachOptions& options);  // {"id":I,"stored":B}

struct ImportOptions {
  std::string manifest;
  bool force_store = false;
  bool allow_duplicates = false;  // else a file whose content hash is stored is not taught again
};
// Teaches every manifest entry (progress on a TTY); continues past failures, which it lists.
int RunImport(const GlobalOptions& global, const ImportOptions& options);

struct ForgetOptions {
  std::int64_t id = 0;
  std::string label;
  std::string mesh;      // every instance taught from a mesh file of this name
  bool dry_run = false;  // {"removed":[ids that would go],"dry_run":true}; nothing removed
};
int RunForget(const GlobalOptions& global, const ForgetOptions& options);

struct ListOptions {
  std::string label;
  bool all = false;  // page through everything (else the first page)
  int page_size = 100;
};
int RunList(const GlobalOptions& global, const ListOptions& options);  // {"instances":[..]}

int RunShow(const GlobalOptions& global, std::int64_t id);
int RunStatus(const GlobalOptions& global);  // {"instances":N,"labels":{L:N},...}
// Standard grpc.health.v1 check; exit 0 only when SERVING.
int RunHealth(const GlobalOptions& global, const std::string& service);
struct ExportOptions {
  // {DIR}: every instance to DIR/instance_<id>.pcd plus DIR/manifest.csv (import reads it), or
  // {ID, FILE}: one instance to FILE.
  std::vector<std::string> targets;
  // The cloud each instance was taught from (full, fused from its views), not the stored
  // (preprocessed, downsampled) one.
  bool as_taught = false;
};
// DIR: {"exported_count":N,"directory":D,"as_taught":B,"skipped":[ids not written: forgotten
// meanwhile, or without a taught cloud]}. ID FILE: {"id":I,"file":F,"as_taught":B,
// "point_count":N}; NOT_FOUND (exit 5) when the instance or its taught cloud is not there.
int RunExport(const GlobalOptions& global, const ExportOptions& options);
// Destination is resolved to an absolute path here (the daemon writes it).
int RunBackup(const GlobalOptions& global);  // into the daemon's backup directory

struct ReviewOptions {
  std::int64_t id = 0;                    // 0: list every item
  std::vector<std::string> teach_labels;  // teach the item with these
  bool drop = false;                      // or discard it
  std::string picture;                    // draw the item's object here (.png, .svg, .pdf)
  std::string export_file;                // write the item's object as PCD
};
// review: {"items":[{"id","created","label","nearest_label","confidence","guesses":[..],
//  "origin","point_count"}],"enabled","bytes","max_entries","max_bytes"}; review ID: that item;
// review ID --teach L: {"review_id","dropped":false,"id","stored"}; --drop: {"review_id",
//  "dropped":true}.
int RunReview(const GlobalOptions& global, const ReviewOptions& options);

}  // namespace affordance::client
