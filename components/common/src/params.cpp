#include "msl/common/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace msl::params {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

const YAML::Node& as_yaml(const void* node) { return *static_cast<const YAML::Node*>(node); }

template <class T>
T scalar_as(const YAML::Node& n, const char* type) {
  if (!n.IsScalar())
    throw std::invalid_argument(std::string("expected ") + type + ", got a " +
                                (n.IsSequence() ? "sequence"
                                 : n.IsMap()    ? "map"
                                                : "null"));
  try {
    return n.as<T>();
  } catch (const YAML::BadConversion&) {
    throw std::invalid_argument(std::string("expected ") + type + ", got '" + n.Scalar() + "'");
  }
}

// Exact integer parse (no detour through double, which would round large values such as ns time stamps);
// "1.5", "1e3" and out-of-range values are errors.
template <class T>
T parse_integer(const YAML::Node& n, const char* type) {
  const std::string text = scalar_as<std::string>(n, type);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
    throw std::invalid_argument(std::string("expected ") + type + ", got '" + text + "'");
  if ((std::is_unsigned_v<T> && v < 0) ||
      (!std::is_unsigned_v<T> && v < static_cast<long long>(std::numeric_limits<T>::lowest())) ||
      static_cast<unsigned long long>(std::max(v, 0LL)) >
          static_cast<unsigned long long>(std::numeric_limits<T>::max()))
    throw std::invalid_argument("value " + text + " does not fit " + type);
  return static_cast<T>(v);
}

template <class T>
class TypedParameter : public Parameter {
 public:
  TypedParameter(std::string key, T* field, std::string description, const char* type)
      : Parameter(std::move(key), std::move(description)), field_(field), type_(type) {
    default_text_ = value_text();
  }
  std::string type_name() const override { return type_; }
  std::string value_text() const override {
    if constexpr (std::is_same_v<T, bool>) {
      return *field_ ? "true" : "false";
    } else if constexpr (std::is_same_v<T, std::string>) {
      return "\"" + *field_ + "\"";
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      std::string s = "[";
      for (std::size_t i = 0; i < field_->size(); ++i) s += (i ? ", " : "") + number_text((*field_)[i]);
      return s + "]";
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      return "[" + join(*field_) + "]";
    } else {
      if constexpr (std::is_integral_v<T>) return std::to_string(*field_);
      return number_text(static_cast<double>(*field_));
    }
  }
  void assign(const void* node) override {
    const YAML::Node& n = as_yaml(node);
    T value{};
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      value = scalar_as<T>(n, type_);
      if constexpr (std::is_same_v<T, std::string>) check_string(value);
    } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                         std::is_same_v<T, std::vector<std::string>>) {
      if (!n.IsSequence())
        throw std::invalid_argument(std::string("expected ") + type_ + " (a YAML sequence)");
      for (const auto& e : n) {
        value.push_back(scalar_as<typename T::value_type>(e, type_));
        if constexpr (std::is_same_v<T, std::vector<double>>) check_number(value.back());
      }
      check_size(value.size());
    } else if constexpr (std::is_floating_point_v<T>) {
      value = scalar_as<T>(n, type_);
      check_number(value);
    } else {
      value = parse_integer<T>(n, type_);
      check_number(static_cast<double>(value));
    }
    *field_ = std::move(value);
  }

 private:
  T* field_;
  const char* type_;
};

}  // namespace

Parameter& Parameter::range(double min, double max) {
  min_ = min;
  max_ = max;
  return *this;
}
Parameter& Parameter::choices(std::vector<std::string> allowed) {
  choices_ = std::move(allowed);
  return *this;
}
Parameter& Parameter::size(std::size_t n) {
  size_ = n;
  return *this;
}
Parameter& Parameter::required() {
  required_ = true;
  return *this;
}

void Parameter::check_number(double v) const {
  if (!std::isfinite(v)) throw std::invalid_argument("value is not finite");
  if (v < min_ || v > max_)
    throw std::invalid_argument("value " + number_text(v) + " outside [" + number_text(min_) + ", " +
                                number_text(max_) + "]");
}
void Parameter::check_string(const std::string& v) const {
  if (!choices_.empty() && std::find(choices_.begin(), choices_.end(), v) == choices_.end())
    throw std::invalid_argument("'" + v + "' is not one of: " + join(choices_));
}
void Parameter::check_size(std::size_t n) const {
  if (size_ != 0 && n != size_)
    throw std::invalid_argument("expected " + std::to_string(size_) + " elements, got " + std::to_string(n));
}

ParameterSet::ParameterSet(std::string component) : component_(std::move(component)) {}
ParameterSet::~ParameterSet() = default;

Parameter& ParameterSet::add(std::unique_ptr<Parameter> p) {
  if (find(p->key())) throw std::logic_error("parameter '" + p->key() + "' declared twice");
  parameters_.push_back(std::move(p));
  return *parameters_.back();
}

#define MSL_DECLARE(T, name)                                                                    \
  Parameter& ParameterSet::declare(const std::string& key, T* field, std::string description) { \
    return add(std::make_unique<TypedParameter<T>>(key, field, std::move(description), name));  \
  }
MSL_DECLARE(bool, "bool")
MSL_DECLARE(int, "int")
MSL_DECLARE(std::int64_t, "int64")
MSL_DECLARE(std::uint32_t, "uint32")
MSL_DECLARE(std::uint64_t, "uint64")
MSL_DECLARE(double, "double")
MSL_DECLARE(std::string, "string")
MSL_DECLARE(std::vector<double>, "list of double")
MSL_DECLARE(std::vector<std::string>, "list of string")
#undef MSL_DECLARE

Parameter* ParameterSet::find(const std::string& key) const {
  for (const auto& p : parameters_)
    if (p->key() == key) return p.get();
  return nullptr;
}

bool ParameterSet::is_prefix(const std::string& key) const {
  const std::string prefix = key + ".";
  return std::any_of(parameters_.begin(), parameters_.end(),
                     [&](const auto& p) { return p->key().compare(0, prefix.size(), prefix) == 0; });
}

void ParameterSet::apply_node(const void* yaml_node, const std::string& prefix, const std::string& source) {
  const YAML::Node& map = as_yaml(yaml_node);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const int line = it->first.Mark().line + 1;
    const std::string where =
        source + ":" + std::to_string(line) + ": " + component_ + ": key '" + key + "': ";
    Parameter* p = find(key);
    if (!p && it->second.IsMap() && is_prefix(key)) {
      apply_node(&it->second, key, source);
      continue;
    }
    if (!p) throw ParameterError(where + "unknown key (see --help for the parameters of " + component_ + ")");
    try {
      p->assign(&it->second);
      p->set_ = true;
    } catch (const std::invalid_argument& e) {
      throw ParameterError(where + e.what());
    }
  }
}

void ParameterSet::load_string(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ParameterError(source + ":" + std::to_string(e.mark.line + 1) + ": " + component_ +
                         ": malformed YAML: " + e.msg);
  }
  if (root.IsNull()) return;  // an empty file keeps every default
  if (!root.IsMap()) throw ParameterError(source + ":1: " + component_ + ": expected a map of parameters");
  apply_node(&root, "", source);
}

void ParameterSet::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(path + ": " + component_ + ": cannot open the configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  load_string(ss.str(), path);
}

void ParameterSet::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string source = "--set " + assignment;
  if (eq == std::string::npos || eq == 0)
    throw ParameterError(source + ": " + component_ + ": expected key=value");
  const std::string key = assignment.substr(0, eq);
  Parameter* p = find(key);
  if (!p) throw ParameterError(source + ": " + component_ + ": key '" + key + "': unknown key");
  YAML::Node value;
  try {
    // `key=` is the empty string (a launcher variable left empty), not YAML's null.
    value = eq + 1 == assignment.size() ? YAML::Node(std::string()) : YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ParameterError(source + ": " + component_ + ": key '" + key + "': malformed value: " + e.msg);
  }
  try {
    p->assign(&value);
    p->set_ = true;
  } catch (const std::invalid_argument& e) {
    throw ParameterError(source + ": " + component_ + ": key '" + key + "': " + e.what());
  }
}

void ParameterSet::check_required() const {
  for (const auto& p : parameters_)
    if (p->required_ && !p->set_)
      throw ParameterError(component_ + ": key '" + p->key() + "': required, but no configuration sets it");
}

std::string ParameterSet::help() const {
  std::ostringstream os;
  os << "Parameters of " << component_ << " (YAML keys; nested maps give dotted keys):\n";
  for (const auto& p : parameters_) {
    os << "  " << p->key() << " (" << p->type_name() << ", default "
       << (p->required_ ? "required" : p->default_text_);
    if (std::isfinite(p->min_) || std::isfinite(p->max_))
      os << ", range [" << number_text(p->min_) << ", " << number_text(p->max_) << "]";
    if (!p->choices_.empty()) os << ", one of: " << join(p->choices_);
    if (p->size_) os << ", " << p->size_ << " elements";
    os << ")\n      " << p->description() << "\n";
  }
  return os.str();
}

std::string ParameterSet::dump() const {
  std::ostringstream os;
  for (const auto& p : parameters_) os << p->key() << ": " << p->value_text() << "\n";
  return os.str();
}

}  // namespace msl::params
