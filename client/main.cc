// affordance: command-line client of affordanced (see client/commands.h for the subcommands).
#include <cairo.h>

#include <CLI/CLI.hpp>

#include "buildinfo/version_text.h"
#include "client/commands.h"
#include "client/help_text.h"
#include "client/option_checks.h"
#include "client/server_address.h"
#include "core/similarity/similarity.h"
#ifdef AFFORDANCE_HAVE_EVAL_COMMAND
#include "client/eval_command.h"
#endif

namespace ac = affordance::client;

int main(int argc, char** argv) {
  CLI::App app("affordance: client of the affordance daemon (affordanced)");
  app.require_subcommand(1);
  app.fallthrough();  // global options are accepted after the subcommand too
  ac::GlobalOptions global;
  app.set_version_flag("--version", [] {
    return affordance::buildinfo::VersionText("affordance",
                                              {std::string("cairo ") + cairo_version_string()});
  });
  app.add_option(
         "--server", global.server,
         "daemon address HOST[:PORT] (default port " + std::to_string(ac::kDefaultPort) + ")")
      ->envname("AFFORDANCE_SERVER")
      ->capture_default_str();
  app.add_option("--token-file", global.token_file, "file holding the bearer token");
  app.add_option("--tls-ca", global.tls_ca, "PEM CA of the daemon's certificate (enables TLS)");
  app.add_option("--tls-cert", global.tls_cert, "client certificate for mTLS (PEM)");
  app.add_option("--tls-key", global.tls_key, "client key for mTLS (PEM)");
  app.add_option("--timeout", global.timeout_s, "per-request deadline in seconds (> 0)")
      ->check(ac::AtLeast(1e-6, false, "SECONDS>0"))
      ->capture_default_str();
  app.add_flag("--json", global.json, "machine-readable output");

  ac::ClassifyOptions classify;
  auto* c = app.add_subcommand("classify", "affordances of one or more object clouds");
  c->add_option("files", classify.files, "PCD or PLY files, - for standard input (or --kinect)");
  c->add_option("--similarity", classify.similarity, "override the daemon's similarity")
      ->check(CLI::IsMember(affordance::core::SimilarityKindNames()));
  c->add_option("--k", classify.k, "override the number of voting neighbours (>= 1)")
      ->check(ac::AtLeast(1));
  c->add_flag("--kinect", classify.kinect, "classify a frame from the daemon's Kinect");
  c->add_option("--view", classify.views,
                "a further view of the object in FILE (repeatable; fused by registration)");
  c->add_option("--frames", classify.frames, "Kinect: frames averaged (default: the daemon's)")
      ->check(ac::AtLeast(1));
  c->add_flag("--scene", classify.scene,
              "the input is a whole scene: find the objects on the support plane, classify each");
  c->add_option("--render", classify.render,
                "with --scene: draw the segmented scene (.png, .svg or .pdf)")
      ->needs("--scene");
  c->add_flag("--profile", classify.profile,
              "with --scene: print where the daemon spent the call's time, stage by stage")
      ->needs("--scene");

  ac::CaptureOptions capture;
  auto* cap = app.add_subcommand("capture", "save a frame from the daemon's Kinect as PCD");
  cap->add_option("--out", capture.out, "PCD file to write")->required();
  cap->add_option("--frames", capture.frames, "frames averaged (default: the daemon's)")
      ->check(ac::AtLeast(1));
  cap->add_flag("--scene", capture.scene, "also classify the frame as a scene");

  ac::RecordOptions record;
  auto* rec = app.add_subcommand("record", "capture frames into DIR (PCD + manifest.csv)");
  rec->add_option("dir", record.directory, "output directory (created)")->required();
  rec->add_option("--frames", record.count, "frames to record")
      ->check(ac::AtLeast(1))
      ->capture_default_str();
  rec->add_option("--average", record.average, "Kinect frames averaged into each recorded frame")
      ->check(ac::AtLeast(1));
  rec->add_option("--interval", record.interval_s, "seconds between recorded frames")
      ->check(ac::AtLeast(0, false));

  ac::TeachOptions teach;
  auto* t = app.add_subcommand("teach", "teach one labelled object cloud");
  t->add_option("file", teach.file,
                "PCD or PLY cloud (- for standard input), or a mesh file (OBJ, STL, PLY with "
                "faces, OFF, glTF)")
      ->required();
  t->add_option("--label", teach.labels, "affordance label (repeatable)")->required();
  t->add_flag("--force-store", teach.force_store, "store even if the learner would not");
  t->add_option("--view", teach.views,
                "a further view of the same object (repeatable; fused by registration)");
  t->add_option("--name", teach.name, "instance name");
  t->add_option("--source", teach.source, "where the cloud comes from");
  t->add_option("--note", teach.note, "free text");
  t->add_option("--scale", teach.mesh_scale, "mesh file units to metres (0.001: millimetres)")
      ->check(ac::Positive());
  t->add_option("--mesh-views", teach.mesh_views, "views rendered from a mesh file")
      ->check(ac::Between(1, 1000, true));
  t->add_flag("--y-up", teach.mesh_y_up, "the mesh file has +y up (glTF); +z otherwise");

  ac::ForgetOptions forget;
  auto* f = app.add_subcommand("forget", "remove instances by id or label");
  auto* forget_id = f->add_option("--id", forget.id, "instance id");
  auto* forget_label = f->add_option("--label", forget.label, "every instance with the label");
  auto* forget_mesh =
      f->add_option("--mesh", forget.mesh, "every instance taught from this mesh file (its name)");
  forget_id->excludes(forget_label);
  forget_mesh->excludes(forget_id)->excludes(forget_label);
  f->add_flag("--dry-run", forget.dry_run, "list what would be forgotten, remove nothing");
  f->require_option(1, 2);

  ac::ListOptions list;
  auto* l = app.add_subcommand("list", "list instances");
  l->add_option("--label", list.label, "only instances with this label");
  l->add_flag("--all", list.all, "every page (default: the first)");
  l->add_option("--page-size", list.page_size, "instances per request")
      ->check(ac::AtLeast(1))
      ->check(CLI::Range(1, 1000));  // the daemon's page limit

  std::int64_t show_id = 0;
  auto* s = app.add_subcommand("show", "one instance in detail");
  s->add_option("id", show_id, "instance id")->required();

  auto* st = app.add_subcommand("status", "daemon status and knowledge base summary");
  std::string health_service;
  auto* h = app.add_subcommand("health", "standard health check; exit 0 only when SERVING");
  h->add_option("--service", health_service, "service name (default: the whole server)");

  ac::ImportOptions import;
  auto* i = app.add_subcommand("import", "teach every object of a file,label manifest");
  i->add_option("manifest", import.manifest, "CSV manifest")->required();
  i->add_flag("--force-store", import.force_store, "store every object");
  i->add_flag("--allow-duplicates", import.allow_duplicates,
              "teach a file again even when an instance with the same content hash exists");

  ac::ExportOptions exported;
  auto* e = app.add_subcommand(
      "export", "write every instance's cloud to DIR (PCD + manifest.csv), or instance ID to FILE");
  std::string export_target, export_file;
  e->add_option("DIR|ID", export_target, "DIR (created) for every instance, or one instance's ID")
      ->required();
  e->add_option("FILE", export_file, "with an ID: the PCD file written");
  e->add_flag("--as-taught", exported.as_taught,
              "the cloud as taught (full, views fused), not the stored downsampled one");

  auto* b = app.add_subcommand(
      "backup", "online copy of the knowledge base, in the daemon's backup directory");

  ac::ReviewOptions review;
  auto* rv = app.add_subcommand("review", "uncertain answers kept for an operator to label");
  rv->add_option("id", review.id, "review item (default: list them all)")->check(ac::AtLeast(1));
  auto* rv_teach = rv->add_option("--teach", review.teach_labels, "teach the item with LABEL");
  rv->add_flag("--drop", review.drop, "discard the item")->excludes(rv_teach);
  rv->add_option("--picture", review.picture, "draw the item's object (.png, .svg or .pdf)");
  rv->add_option("--export", review.export_file, "write the item's object as PCD");

#ifdef AFFORDANCE_HAVE_EVAL_COMMAND
  int eval_exit_code = ac::kExitOk;
  ac::RegisterEvalCommand(app, &eval_exit_code);
#endif

  app.footer("\n" + ac::ExamplesFor("") + "\nExit codes:\n" + ac::ExitCodeTable());
  for (CLI::App* sub : app.get_subcommands({}))
    sub->footer("\n" + ac::ExamplesFor(sub->get_name()));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version
    // `eval --json` is eval's own flag: it asks for a JSON error as much as the global one.
    bool json = global.json;
    for (const CLI::App* sub : app.get_subcommands({})) {
      const CLI::Option* flag = sub->get_option_no_throw("--json");
      if (flag != nullptr && flag->count() > 0) json = true;
    }
    ac::SetJsonErrors(json);
    return ac::ReportUsage(error.what());
  }
  ac::SetJsonErrors(global.json);
  global.server = ac::WithDefaultPort(global.server);

  if (c->parsed()) {
    return classify.scene ? ac::RunClassifyScene(global, classify)
                          : ac::RunClassify(global, classify);
  }
  if (cap->parsed()) return ac::RunCapture(global, capture);
  if (rec->parsed()) return ac::RunRecord(global, record);
  if (t->parsed()) return ac::RunTeach(global, teach);
  if (f->parsed()) return ac::RunForget(global, forget);
  if (l->parsed()) return ac::RunList(global, list);
  if (s->parsed()) return ac::RunShow(global, show_id);
  if (st->parsed()) return ac::RunStatus(global);
  if (h->parsed()) return ac::RunHealth(global, health_service);
  if (i->parsed()) return ac::RunImport(global, import);
  if (e->parsed()) {
    exported.targets = {export_target};
    if (e->count("FILE") > 0) exported.targets.push_back(export_file);
    return ac::RunExport(global, exported);
  }
  if (b->parsed()) return ac::RunBackup(global);
  if (rv->parsed()) return ac::RunReview(global, review);
#ifdef AFFORDANCE_HAVE_EVAL_COMMAND
  if (app.got_subcommand("eval")) return eval_exit_code;
#endif
  return ac::kExitUsage;
}
