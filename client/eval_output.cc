#include "client/eval_output.h"

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "client/eval_generalisation.h"

namespace affordance::client {

void AppendFormat(std::string* out, const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    const std::size_t at = out->size();
    out->resize(at + static_cast<std::size_t>(n) + 1);
    std::vsnprintf(out->data() + at, static_cast<std::size_t>(n) + 1, format, again);
    out->resize(at + static_cast<std::size_t>(n));
  }
  va_end(again);
}

core::Status WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) return core::Internal("cannot write " + path);
  return core::Status::Ok();
}

namespace {

core::Status WriteEvalReport(const EvalOutput& output, const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return core::InvalidArgument("cannot create " + directory + ": " + error.message());
  AFF_RETURN_IF_ERROR(WriteTextFile(directory + "/report.json", output.json.dump(2) + "\n"));
  const std::string body =
      output.markdown.empty() ? "```\n" + output.text + "```\n" : output.markdown;
  AFF_RETURN_IF_ERROR(WriteTextFile(directory + "/report.md", "# " + output.title + "\n\n" + body));
  return output.pictures ? output.pictures(directory) : core::Status::Ok();
}

}  // namespace

int EmitEval(const EvalOutput& output, bool json, const std::string& report_dir) {
  if (!report_dir.empty()) {
    const core::Status written = WriteEvalReport(output, report_dir);
    if (!written.ok()) return FailEval(json, written);
  }
  if (json) {
    std::cout << output.json.dump() << "\n";
  } else {
    std::cout << output.text;
  }
  return 0;
}

}  // namespace affordance::client
