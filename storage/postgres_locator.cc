#include "storage/postgres_locator.h"

#include <string_view>

namespace affordance::storage {
namespace {

bool StartsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

// Drops every "password=..." parameter of a "k=v&k=v" query (the part after '?').
std::string WithoutPasswordParameter(std::string_view query) {
  std::string kept;
  std::size_t start = 0;
  while (start <= query.size()) {
    const std::size_t end = std::min(query.find('&', start), query.size());
    const std::string_view parameter = query.substr(start, end - start);
    if (!parameter.empty() && !StartsWith(parameter, "password=")) {
      if (!kept.empty()) kept += '&';
      kept += parameter;
    }
    start = end + 1;
  }
  return kept;
}

}  // namespace

bool IsPostgresLocator(const std::string& locator) {
  return StartsWith(locator, "postgresql://") || StartsWith(locator, "postgres://");
}

std::string RedactLocator(const std::string& locator) {
  const std::size_t scheme_end = locator.find("://");
  if (scheme_end == std::string::npos) return locator;
  const std::size_t authority_start = scheme_end + 3;
  const std::size_t authority_end =
      std::min(locator.find_first_of("/?#", authority_start), locator.size());
  std::string authority = locator.substr(authority_start, authority_end - authority_start);
  const std::size_t at = authority.rfind('@');
  if (at != std::string::npos) {
    const std::size_t colon = authority.find(':');
    if (colon < at) authority.erase(colon, at - colon);
  }
  std::string redacted = locator.substr(0, authority_start) + authority;
  const std::string rest = locator.substr(authority_end);
  const std::size_t question = rest.find('?');
  if (question == std::string::npos) return redacted + rest;
  const std::size_t hash = std::min(rest.find('#', question), rest.size());
  const std::string query =
      WithoutPasswordParameter(std::string_view(rest).substr(question + 1, hash - question - 1));
  redacted += rest.substr(0, question);
  if (!query.empty()) redacted += "?" + query;
  return redacted + rest.substr(hash);
}

}  // namespace affordance::storage
