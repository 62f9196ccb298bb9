#include "msl/recorder/message_definitions.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace msl::recorder {

namespace {

const std::set<std::string>& primitive_msg_types() {
  static const std::set<std::string> kTypes{"bool",   "byte",    "char",    "int8",   "uint8",
                                            "int16",  "uint16",  "int32",   "uint32", "int64",
                                            "uint64", "float32", "float64", "string", "wstring"};
  return kTypes;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// ---- IDL tokenizer and parser (the subset rosidl emits) ----

struct Token {
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& src, const std::string& source) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = src.size();
  bool line_start = true;
  while (i < n) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // preprocessor line
      while (i < n && src[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < n && src[i + 1] == '/') {
      while (i < n && src[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < n && src[i + 1] == '*') {
      i += 2;
      while (i + 1 < n && !(src[i] == '*' && src[i + 1] == '/')) {
        if (src[i] == '\n') ++line;
        ++i;
      }
      i += 2;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < n && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '_' ||
                       (src[j] == ':' && j + 1 < n && src[j + 1] == ':'))) {
        j += src[j] == ':' ? 2 : 1;
      }
      out.push_back({src.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      std::size_t j = i + 1;
      while (j < n && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '.' ||
                       ((src[j] == '-' || src[j] == '+') && (src[j - 1] == 'e' || src[j - 1] == 'E'))))
        ++j;
      out.push_back({src.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < n && src[j] != '"') j += src[j] == '\\' ? 2 : 1;
      out.push_back({src.substr(i, j + 1 - i), line});
      i = j + 1;
      continue;
    }
    if (std::string("{}();<>[]=,@").find(c) != std::string::npos) {
      out.push_back({std::string(1, c), line});
      ++i;
      continue;
    }
    throw std::runtime_error(source + ":" + std::to_string(line) + ": unexpected character '" +
                             std::string(1, c) + "'");
  }
  return out;
}

struct Field {
  std::string type;  // msg type incl. array suffix
  std::string name;
  std::string default_value;
};
struct Constant {
  std::string type, name, value;
};
struct Struct {
  std::string package, name;
  std::vector<Field> fields;
};

std::string number_text(const std::string& v) {
  // 0.0 -> 0, 1.0 -> 1 (as the ROS .msg files write them); anything else as written.
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end && *end == '\0' && std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 1e15) {
    std::ostringstream os;
    os << static_cast<long long>(d);
    return os.str();
  }
  return v;
}

class IdlParser {
 public:
  IdlParser(std::vector<Token> tokens, std::string source)
      : t_(std::move(tokens)), source_(std::move(source)) {}

  std::map<std::string, std::string> parse() {
    std::vector<std::string> modules;
    parse_scope(modules);
    std::map<std::string, std::string> out;
    for (const auto& s : structs_) {
      std::ostringstream os;
      auto it = constants_.find(s.package + "/" + s.name);
      if (it != constants_.end()) {
        for (const auto& c : it->second) os << c.type << " " << c.name << "=" << c.value << "\n";
        if (!s.fields.empty()) os << "\n";
      }
      for (const auto& f : s.fields) {
        os << f.type << " " << f.name;
        if (!f.default_value.empty()) os << " " << f.default_value;
        os << "\n";
      }
      out[s.package + "/msg/" + s.name] = os.str();
    }
    return out;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    const int line = pos_ < t_.size() ? t_[pos_].line : (t_.empty() ? 0 : t_.back().line);
    const std::string tok = pos_ < t_.size() ? t_[pos_].text : "end of file";
    throw std::runtime_error(source_ + ":" + std::to_string(line) + ": " + what + " at '" + tok + "'");
  }
  bool at_end() const { return pos_ >= t_.size(); }
  const std::string& peek() const {
    static const std::string kEnd;
    return at_end() ? kEnd : t_[pos_].text;
  }
  std::string take() {
    if (at_end()) error("unexpected end");
    return t_[pos_++].text;
  }
  void expect(const std::string& s) {
    if (peek() != s) error("expected '" + s + "'");
    ++pos_;
  }

  // Annotations: returns the value of @default(value=X) if present, skips all others.
  std::string annotations() {
    std::string def;
    while (peek() == "@") {
      ++pos_;
      const std::string name = take();
      if (peek() == "(") {
        ++pos_;
        std::vector<std::string> inner;
        int depth = 1;
        while (depth > 0) {
          const std::string x = take();
          if (x == "(") ++depth;
          if (x == ")") --depth;
          if (depth > 0) inner.push_back(x);
        }
        if (name == "default") {
          // value = X
          for (std::size_t k = 0; k + 2 < inner.size(); ++k)
            if (inner[k] == "value" && inner[k + 1] == "=") def = inner[k + 2];
        }
      }
    }
    return def;
  }

  std::string package_of(const std::vector<std::string>& modules) const {
    return modules.empty() ? std::string() : modules.front();
  }

  std::string map_type(const std::string& idl, const std::string& pkg) {
    static const std::map<std::string, std::string> kMap{
        {"boolean", "bool"},  {"octet", "byte"},     {"char", "char"},     {"wchar", "wchar"},
        {"int8", "int8"},     {"uint8", "uint8"},    {"int16", "int16"},   {"uint16", "uint16"},
        {"int32", "int32"},   {"uint32", "uint32"},  {"int64", "int64"},   {"uint64", "uint64"},
        {"short", "int16"},   {"long", "int32"},     {"float", "float32"}, {"double", "float64"},
        {"string", "string"}, {"wstring", "wstring"}};
    auto it = kMap.find(idl);
    if (it != kMap.end()) return it->second;
    // Qualified reference a::msg::B -> a/B (bare B within the same package, as the ROS .msg files write it).
    const auto first = idl.find("::");
    if (first == std::string::npos) return idl;  // same scope
    const std::string p = idl.substr(0, first);
    const std::string name = idl.substr(idl.rfind("::") + 2);
    return p == pkg ? name : p + "/" + name;
  }

  // A type spec: sequence<T[, N]>, string[<N>], unsigned long ..., or a (qualified) name.
  std::string type_spec(const std::string& pkg) {
    std::string first = take();
    if (first == "sequence") {
      expect("<");
      const std::string inner = type_spec(pkg);
      std::string bound;
      if (peek() == ",") {
        ++pos_;
        bound = take();
      }
      expect(">");
      return inner + (bound.empty() ? "[]" : "[<=" + bound + "]");
    }
    if (first == "string" || first == "wstring") {
      if (peek() == "<") {
        ++pos_;
        const std::string bound = take();
        expect(">");
        return map_type(first, pkg) + "<=" + bound;
      }
      return map_type(first, pkg);
    }
    if (first == "unsigned") {
      std::string rest = take();
      if (rest == "long" && peek() == "long") {
        ++pos_;
        return "uint64";
      }
      return rest == "short" ? "uint16" : "uint32";
    }
    if (first == "long" && peek() == "long") {
      ++pos_;
      return "int64";
    }
    if (first == "long" && peek() == "double") error("long double has no ROS type");
    return map_type(first, pkg);
  }

  void parse_scope(std::vector<std::string>& modules) {
    while (!at_end() && peek() != "}") {
      annotations();
      const std::string kw = take();
      if (kw == "module") {
        const std::string name = take();
        expect("{");
        modules.push_back(name);
        parse_scope(modules);
        modules.pop_back();
        expect("}");
        expect(";");
      } else if (kw == "struct") {
        parse_struct(modules);
      } else if (kw == "const") {
        const std::string pkg = package_of(modules);
        const std::string type = type_spec(pkg);
        const std::string name = take();
        expect("=");
        std::string value = take();
        if (value.size() >= 2 && value.front() == '"') value = value.substr(1, value.size() - 2);
        expect(";");
        // module Name_Constants { const ... } belongs to struct Name.
        const std::string owner = modules.empty() ? "" : modules.back();
        const auto suffix = std::string("_Constants");
        if (owner.size() <= suffix.size() ||
            owner.compare(owner.size() - suffix.size(), suffix.size(), suffix))
          error("constant outside a <Struct>_Constants module");
        constants_[pkg + "/" + owner.substr(0, owner.size() - suffix.size())].push_back({type, name, value});
      } else if (kw == "typedef" || kw == "enum" || kw == "union") {
        error("'" + kw + "' is not supported");
      } else {
        --pos_;
        error("unexpected token");
      }
    }
  }

  void parse_struct(const std::vector<std::string>& modules) {
    Struct s;
    s.package = package_of(modules);
    s.name = take();
    if (modules.size() != 2 || modules[1] != "msg") error("struct outside module <pkg>::msg");
    expect("{");
    while (peek() != "}") {
      const std::string def = annotations();
      std::string type = type_spec(s.package);
      const std::string name = take();
      if (peek() == "[") {
        ++pos_;
        const std::string n = take();
        expect("]");
        type += "[" + n + "]";
      }
      expect(";");
      s.fields.push_back({type, name, def.empty() ? def : number_text(def)});
    }
    expect("}");
    expect(";");
    structs_.push_back(std::move(s));
  }

  std::vector<Token> t_;
  std::string source_;
  std::size_t pos_ = 0;
  std::vector<Struct> structs_;
  std::map<std::string, std::vector<Constant>> constants_;
};

}  // namespace

std::string ros_type_from_dds(const std::string& dds) {
  // pkg::msg::dds_::Name_
  const std::string marker = "::dds_::";
  const auto m = dds.find(marker);
  if (m == std::string::npos || dds.size() < m + marker.size() + 2 || dds.back() != '_') return "";
  const std::string ns = dds.substr(0, m);  // pkg::msg
  const auto sep = ns.find("::");
  if (sep == std::string::npos) return "";
  std::string name = dds.substr(m + marker.size());
  name.pop_back();
  return ns.substr(0, sep) + "/" + ns.substr(sep + 2) + "/" + name;
}

std::string dds_type_from_ros(const std::string& ros) {
  const auto a = ros.find('/');
  const auto b = ros.rfind('/');
  if (a == std::string::npos || a == b) return "";
  return ros.substr(0, a) + "::" + ros.substr(a + 1, b - a - 1) + "::dds_::" + ros.substr(b + 1) + "_";
}

std::map<std::string, std::string> idl_to_msg(const std::string& idl, const std::string& source) {
  IdlParser parser(tokenize(idl, source), source);
  return parser.parse();
}

std::vector<std::string> msg_dependencies(const std::string& msg_text, const std::string& package) {
  std::vector<std::string> deps;
  std::istringstream in(msg_text);
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    std::string type = line.substr(0, line.find_first_of(" \t"));
    type = type.substr(0, type.find('['));
    type = type.substr(0, type.find("<="));
    if (primitive_msg_types().count(type)) continue;
    std::string full;
    const auto slash = type.find('/');
    if (slash == std::string::npos)
      full = type == "Header" ? "std_msgs/msg/Header" : package + "/msg/" + type;
    else if (type.find('/', slash + 1) == std::string::npos)
      full = type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
    else
      full = type;
    bool seen = false;
    for (const auto& d : deps) seen = seen || d == full;
    if (!seen) deps.push_back(full);
  }
  return deps;
}

std::optional<std::string> MessageDefinitions::ros2msg(const std::string& ros_type,
                                                       std::string* missing) const {
  auto root = msgs_.find(ros_type);
  if (root == msgs_.end()) {
    if (missing) *missing = ros_type;
    return std::nullopt;
  }
  // As rosbag2 writes it (rosbag2_cpp LocalMessageDefinitionSource): each type's dependencies in sorted
  // order, depth first, each once, after "\n", 80 '=' and "MSG: pkg/Type", the name as the fields write it.
  const auto field_form = [](const std::string& type) {
    const auto first = type.find('/'), second = type.rfind('/');
    return first == second ? type : type.substr(0, first) + type.substr(second);
  };
  std::set<std::string> done{ros_type};
  bool ok = true;
  std::function<std::string(const std::string&)> full_text = [&](const std::string& type) {
    std::string text = msgs_.at(type);
    std::vector<std::string> deps = msg_dependencies(text, type.substr(0, type.find('/')));
    std::sort(deps.begin(), deps.end(),
              [&](const std::string& a, const std::string& b) { return field_form(a) < field_form(b); });
    for (const auto& dep : deps) {
      if (!ok || done.count(dep)) continue;
      if (!msgs_.count(dep)) {
        if (missing) *missing = dep;
        ok = false;
        break;
      }
      done.insert(dep);
      text += "\n" + std::string(80, '=') + "\nMSG: " + field_form(dep) + "\n" + full_text(dep);
    }
    return text;
  };
  std::string text = full_text(ros_type);
  if (!ok) return std::nullopt;
  return text;
}

}  // namespace msl::recorder
