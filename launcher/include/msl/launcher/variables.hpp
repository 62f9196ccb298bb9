// `${VAR}` substitution in deployment files (docker compose syntax). DDS-free.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>

namespace msl::launcher {

/// Looks a variable up; nullopt = undefined.
using VariableLookup = std::function<std::optional<std::string>(const std::string&)>;

struct Substitution {
  std::string text;            ///< the result (valid when error is empty)
  std::string error;           ///< why substitution failed ("" = ok)
  std::set<std::string> used;  ///< variables referenced
};

/// Expands `${VAR}`, `${VAR:-default}` (default when unset or empty), `${VAR:?message}` (error when unset or
/// empty) and `$$` (a literal `$`). An undefined `${VAR}` is an error, never an empty string: a typo must not
/// silently become a path like "/data/".
Substitution substitute(const std::string& text, const VariableLookup& lookup);

}  // namespace msl::launcher
