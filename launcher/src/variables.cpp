#include "msl/launcher/variables.hpp"

#include <cctype>

namespace msl::launcher {
namespace {
bool valid_name(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}
}  // namespace

Substitution substitute(const std::string& text, const VariableLookup& lookup) {
  Substitution out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c != '$') {
      out.text += c;
      ++i;
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '$') {
      out.text += '$';
      i += 2;
      continue;
    }
    if (i + 1 >= text.size() || text[i + 1] != '{') {
      out.text += c;  // a lone '$' (e.g. in a shell argument) stays as it is
      ++i;
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string::npos) {
      out.error = "unterminated '${' in '" + text + "'";
      return out;
    }
    const std::string body = text.substr(i + 2, close - i - 2);
    std::string name = body;
    std::string op;
    std::string arg;
    if (const std::size_t colon = body.find(':'); colon != std::string::npos) {
      name = body.substr(0, colon);
      op = body.substr(colon, 2);
      arg = colon + 2 <= body.size() ? body.substr(colon + 2) : "";  // "${X:}" has no operator (fuzz crash)
      if (op != ":-" && op != ":?") {
        out.error = "unsupported '${" + body + "}' (use ${VAR}, ${VAR:-default} or ${VAR:?message})";
        return out;
      }
    }
    if (!valid_name(name)) {
      out.error = "bad variable name '" + name + "' in '" + text + "'";
      return out;
    }
    out.used.insert(name);
    const std::optional<std::string> value = lookup ? lookup(name) : std::nullopt;
    if (op == ":-") {
      out.text += (value && !value->empty()) ? *value : arg;
    } else if (op == ":?") {
      if (!value || value->empty()) {
        out.error = "variable " + name + " is not set: " + (arg.empty() ? "it is required" : arg);
        return out;
      }
      out.text += *value;
    } else {
      if (!value) {
        out.error = "undefined variable ${" + name +
                    "} (define it under 'variables:', in the environment or with "
                    "--set " +
                    name + "=VALUE)";
        return out;
      }
      out.text += *value;
    }
    i = close + 1;
  }
  return out;
}

}  // namespace msl::launcher
