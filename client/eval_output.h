#pragma once
// The answer of an `eval` mode, given the same way whichever mode ran (classification with
// --test, --cv or --split, --all-methods, --scenes, --views, --crops, --crop-frames, --sensors):
// with --json one JSON document on stdout, else the text for a person; and with --report DIR,
// in every mode, DIR/report.json (the same document), DIR/report.md and the mode's pictures.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/status.h"

namespace affordance::client {

struct EvalOutput {
  std::string title;    // report.md's heading, e.g. "Scene segmentation"
  nlohmann::json json;  // the --json document
  std::string text;     // for a person (fixed-width lines)
  // report.md's body; empty: the text, verbatim.
  std::string markdown;
  // Writes the mode's pictures into the report directory (which exists); may be empty.
  std::function<core::Status(const std::string& directory)> pictures;
};

// Writes the report when `report_dir` is set (created when missing), then prints the JSON or the
// text. Exit code 0, or FailEval's for a report that cannot be written.
int EmitEval(const EvalOutput& output, bool json, const std::string& report_dir);

// printf into the end of `out`.
void AppendFormat(std::string* out, const char* format, ...) __attribute__((format(printf, 2, 3)));

// Writes `text` to `path`; Internal naming the file when it cannot.
core::Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace affordance::client
