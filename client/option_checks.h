#pragma once
// CLI11 validators for numeric options, with messages a user can act on ("--k: must be an
// integer >= 1, got 0"); a failing check is a usage error (exit 2).
#include <CLI/CLI.hpp>
#include <limits>
#include <string>

namespace affordance::client {

// Accepts a number in [min, max] (above min when `above_min`; an integer when `integer`);
// `bound` ends the message "must be <bound>, got <value>", `name` is what --help shows.
inline CLI::Validator Bounded(double min, double max, bool above_min, bool integer,
                              const std::string& bound, const std::string& name) {
  return CLI::Validator(
      [=](std::string& value) -> std::string {
        double number = 0;
        std::size_t used = 0;
        try {
          number = std::stod(value, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        const bool whole =
            !integer || number == static_cast<double>(static_cast<long long>(number));
        const bool low_ok = above_min ? number > min : number >= min;
        if (used != value.size() || !whole || !low_ok || !(number <= max)) {
          return "must be " + bound + ", got " + value;
        }
        return "";
      },
      name);
}

// Accepts a number >= `min` (an integer when `integer`); `name` is what --help shows.
inline CLI::Validator AtLeast(double min, bool integer = true, std::string name = "") {
  const std::string bound =
      (integer ? "an integer >= " : "a number >= ") +
      (integer ? std::to_string(static_cast<long long>(min)) : CLI::detail::to_string(min));
  return Bounded(min, std::numeric_limits<double>::infinity(), false, integer, bound,
                 !name.empty() ? name
                 : integer     ? "INT>=" + std::to_string(static_cast<long long>(min))
                               : "NUM>=" + bound.substr(12));
}

// Accepts a number > 0.
inline CLI::Validator Positive() {
  return Bounded(0, std::numeric_limits<double>::infinity(), true, false, "a number > 0", "NUM>0");
}

// Accepts a number in [min, max] (an integer when `integer`).
inline CLI::Validator Between(double min, double max, bool integer = false) {
  const std::string range =
      "[" + CLI::detail::to_string(min) + ", " + CLI::detail::to_string(max) + "]";
  return Bounded(min, max, false, integer, (integer ? "an integer in " : "a number in ") + range,
                 (integer ? "INT in " : "NUM in ") + range);
}

}  // namespace affordance::client
