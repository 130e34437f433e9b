#include "client/help_text.h"

#include <map>
#include <utility>
#include <vector>

#include "client/connection.h"

namespace affordance::client {

std::string ExitCodeTable() {
  static const std::vector<std::pair<int, const char*>> kCodes = {
      {kExitOk, "success"},
      {kExitOther, "any other error (the daemon failed internally, a file could not be written)"},
      {kExitUsage, "usage: unknown option, missing or out-of-range argument"},
      {kExitBadInput, "invalid input: the daemon or the CLI rejected a cloud, label or manifest"},
      {kExitUnavailable, "unavailable: the daemon cannot be reached or is not serving yet"},
      {kExitNotFound, "not found: no such instance, local file or directory"},
      {kExitDeadline, "deadline exceeded: no answer within --timeout"},
      {kExitDenied, "denied: missing or wrong token (--token-file), or not allowed"},
  };
  std::string table;
  for (const auto& [code, meaning] : kCodes) {
    table += "  " + std::to_string(code) + "  " + meaning + "\n";
  }
  return table;
}

std::string ExamplesFor(const std::string& subcommand) {
  static const std::map<std::string, std::vector<const char*>> kExamples = {
      {"",
       {"affordance health", "affordance classify tests/data/osd_sample/learn9_obj1.pcd",
        "AFFORDANCE_SERVER=robot.local affordance --json status"}},
      {"classify",
       {"affordance classify a.pcd b.ply", "affordance classify --k 5 --similarity icp a.pcd",
        "cat a.pcd | affordance classify -", "affordance classify a.pcd --view b.pcd",
        "affordance classify --scene frame.pcd --render scene.svg",
        "affordance classify --kinect --frames 5"}},
      {"capture",
       {"affordance capture --out frame.pcd", "affordance capture --out frame.pcd --scene"}},
      {"record", {"affordance record frames/ --frames 10 --interval 0.5"}},
      {"teach",
       {"affordance teach mug.pcd --label grab_pull", "affordance teach - --label rigid < box.pcd",
        "affordance teach door.pcd --label grab_push --force-store --name door1",
        "affordance teach a.pcd --view b.pcd --label rigid"}},
      {"forget", {"affordance forget --id 12", "affordance forget --label rigid --dry-run"}},
      {"list", {"affordance list", "affordance list --label rigid --all --json"}},
      {"show", {"affordance show 12", "affordance --json show 12"}},
      {"status", {"affordance status", "affordance --json status"}},
      {"health", {"affordance health", "affordance --server robot.local:50051 health"}},
      {"import",
       {"affordance import tests/data/osd_sample/manifest.csv",
        "affordance import labelled.csv --allow-duplicates"}},
      {"export",
       {"affordance export exported/", "affordance export 12 mug.pcd --as-taught",
        "affordance export --as-taught exported_full/"}},
      {"backup", {"affordance backup", "affordance --json backup"}},
      {"review",
       {"affordance review", "affordance review 7 --picture review7.png",
        "affordance review 7 --teach grab_pull", "affordance review 8 --drop"}},
      {"eval",
       {"affordance eval --train learn/labeled.csv --cv 5",
        "affordance eval --train learn.csv --test validation.csv --learner ib2 --json"}},
  };
  const auto found = kExamples.find(subcommand);
  if (found == kExamples.end()) return "";
  std::string text = "Examples:\n";
  for (const char* line : found->second) text += std::string("  ") + line + "\n";
  return text;
}

}  // namespace affordance::client
