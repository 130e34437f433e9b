#pragma once
// How the CLI states an answer: "box 0.97", or "unknown (nearest: cylinder 0.31)" when the
// daemon rejected the query (the confidence is that of the label the neighbours vote for).
#include <cstdio>
#include <string>

namespace affordance::client {

inline std::string AnswerText(const std::string& label, const std::string& nearest_label,
                              double confidence) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", confidence);
  if (label == "unknown") return "unknown (nearest: " + nearest_label + " " + buffer + ")";
  return label + " " + buffer;
}

}  // namespace affordance::client
