// Typed component parameters from YAML: defaults declared once (in the struct the field belongs to), every
// key validated, errors naming file, line and key. DDS-free.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace msl::params {

/// A bad configuration: what() is "<source>:<line>: key '<key>': <reason>".
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One declared parameter; the setters refine its validation and return *this for chaining.
class Parameter {
 public:
  virtual ~Parameter() = default;
  /// Inclusive numeric range (numbers) or element range (vectors of numbers).
  Parameter& range(double min, double max);
  /// Allowed values of a string parameter.
  Parameter& choices(std::vector<std::string> allowed);
  /// Exact element count of a vector parameter.
  Parameter& size(std::size_t n);
  /// Must be given by the configuration (no usable default, e.g. a calibration).
  Parameter& required();

  const std::string& key() const { return key_; }
  const std::string& description() const { return description_; }

 protected:
  friend class ParameterSet;
  Parameter(std::string key, std::string description)
      : key_(std::move(key)), description_(std::move(description)) {}
  virtual std::string type_name() const = 0;
  virtual std::string value_text() const = 0;
  /// Parses and checks a YAML node (opaque pointer to YAML::Node); throws std::invalid_argument with the
  /// reason.
  virtual void assign(const void* yaml_node) = 0;
  void check_number(double v) const;
  void check_string(const std::string& v) const;
  void check_size(std::size_t n) const;

  std::string key_;
  std::string description_;
  std::string default_text_;
  double min_ = -std::numeric_limits<double>::infinity();
  double max_ = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices_;
  std::size_t size_ = 0;  // 0 = any
  bool required_ = false;
  bool set_ = false;
};

/// The parameters of one component. Fields are bound by pointer; they keep their in-code defaults unless the
/// YAML file or a `--set key=value` override says otherwise. Nested YAML maps become dotted keys
/// (`ml.min_count`).
class ParameterSet {
 public:
  explicit ParameterSet(std::string component);
  ~ParameterSet();
  ParameterSet(const ParameterSet&) = delete;
  ParameterSet& operator=(const ParameterSet&) = delete;

  Parameter& declare(const std::string& key, bool* field, std::string description);
  Parameter& declare(const std::string& key, int* field, std::string description);
  Parameter& declare(const std::string& key, std::int64_t* field, std::string description);
  Parameter& declare(const std::string& key, std::uint32_t* field, std::string description);
  Parameter& declare(const std::string& key, std::uint64_t* field, std::string description);
  Parameter& declare(const std::string& key, double* field, std::string description);
  Parameter& declare(const std::string& key, std::string* field, std::string description);
  Parameter& declare(const std::string& key, std::vector<double>* field, std::string description);
  Parameter& declare(const std::string& key, std::vector<std::string>* field, std::string description);

  /// Applies a YAML file; throws ParameterError (malformed YAML, unknown key, wrong type, out of range).
  void load_file(const std::string& path);
  /// Applies YAML text; `source` names it in errors.
  void load_string(const std::string& yaml, const std::string& source);
  /// Applies `key=value` (value in YAML syntax, e.g. `a.b=3` or `v=[1, 2]`).
  void apply_override(const std::string& assignment);
  /// Throws ParameterError for a required parameter nobody set.
  void check_required() const;

  /// Every parameter with type, default, range and description, for --help.
  std::string help() const;
  /// Current values as YAML (flat dotted keys), for logs.
  std::string dump() const;
  const std::string& component() const { return component_; }

 private:
  Parameter& add(std::unique_ptr<Parameter> p);
  Parameter* find(const std::string& key) const;
  bool is_prefix(const std::string& key) const;
  void apply_node(const void* yaml_node, const std::string& prefix, const std::string& source);

  std::string component_;
  std::vector<std::unique_ptr<Parameter>> parameters_;
};

}  // namespace msl::params
