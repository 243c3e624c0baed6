#pragma once
// Strict reading of YAML configuration files: every key must be known, none
// may appear twice, every number lies within bounds that the error names in
// plain figures, and every error says file:line and the dotted key
// ("learner.gamma"). A typo (`gama:`) is an error, not a silent default.
//
// Used inside parsers: problems are thrown as ConfigError and turned into a
// Status at the parser's boundary.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace agv::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A number the way people write it in an error: 0.999, 1000000, 32.
std::string plain(double v);

// A seed as people write one: digits only, 0 .. 2^64 - 1 ("-1", "1e23" and
// 2^64 are not seeds, rather than wrapped or clamped ones).
std::optional<std::uint64_t> parse_seed(const std::string& text);
inline constexpr const char* kSeedRange = "a whole number in [0, 18446744073709551615]";

// The first key of mapping `node` that is not in `known`, or that appears
// twice, with what is wrong; none when every key is fine.
struct KeyProblem {
  YAML::Node at;
  std::string key, what;
};
std::optional<KeyProblem> key_problem(const YAML::Node& node, const std::vector<const char*>& known);

class Section {
 public:
  // `node` must be a mapping; `prefix` is its dotted name ("learner"), empty
  // for the root. Refuses keys outside `known` and keys given twice.
  Section(const YAML::Node& node, std::string prefix, std::string file, const std::vector<const char*>& known);

  bool has(const char* key) const { return static_cast<bool>(node_[key]); }
  YAML::Node child(const char* key) const { return node_[key]; }
  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  // Each reads `key` into `out` when present (else leaves the default), and
  // refuses values outside [lo, hi] or of another type.
  void number(const char* key, double& out, double lo, double hi) const;
  void number(const char* key, float& out, double lo, double hi) const;
  void integer(const char* key, long& out, long lo, long hi) const;
  void integer(const char* key, int& out, long lo, long hi) const;
  void integer(const char* key, std::size_t& out, long lo, long hi) const;
  void seed(const char* key, std::uint64_t& out) const;  // 0 .. 2^64 - 1, written as a whole number
  void boolean(const char* key, bool& out) const;
  void text(const char* key, std::string& out, std::initializer_list<const char*> allowed) const;
  void texts(const char* key, std::vector<std::string>& out, int count_max, std::initializer_list<const char*> allowed) const;
  void sizes(const char* key, std::vector<int>& out, int count_max, long lo, long hi) const;

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const;

 private:
  std::string one_of(const char* key, const YAML::Node& v, std::initializer_list<const char*> allowed) const;
  double read_number(const char* key, const YAML::Node& v, double lo, double hi, bool whole) const;

  YAML::Node node_;
  std::string prefix_, file_;
};

}  // namespace agv::config
