#pragma once
// CLI11 validators for numeric options, with messages a user can act on ("--k: must be an
// integer >= 1, got 0"); a failing check is a usage error (exit 2).
#include <CLI/CLI.hpp>
#include <string>

namespace affordance::client {

// Accepts a number >= `min` (an integer when `integer`); `name` is what --help shows.
inline CLI::Validator AtLeast(double min, bool integer = true, std::string name = "") {
  const std::string bound =
      (integer ? "an integer >= " : "a number >= ") +
      (integer ? std::to_string(static_cast<long long>(min)) : CLI::detail::to_string(min));
  return CLI::Validator(
      [min, integer, bound](std::string& value) -> std::string {
        double number = 0;
        std::size_t used = 0;
        try {
          number = std::stod(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool whole =
            !integer || number == static_cast<double>(static_cast<long long>(number));
        if (used != value.size() || !whole || !(number >= min)) {
          return "must be " + bound + ", got " + value;
        }
        return "";
      },
      !name.empty() ? name
      : integer     ? "INT>=" + std::to_string(static_cast<long long>(min))
                    : "NUM>=" + bound.substr(12));
}

}  // namespace affordance::client
