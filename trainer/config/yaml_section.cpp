#include "config/yaml_section.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace agv::config {

std::string plain(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

}  // namespace

std::optional<KeyProblem> key_problem(const YAML::Node& node, const std::vector<const char*>& known) {
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      return KeyProblem{kv.first, key, "unknown key (known: " + list + ")"};
    }
    if (!seen.insert(key).second) return KeyProblem{kv.first, key, "given twice"};
  }
  return std::nullopt;
}

Section::Section(const YAML::Node& node, std::string prefix, std::string file, const std::vector<const char*>& known)
    : node_(node), prefix_(std::move(prefix)), file_(std::move(file)) {
  if (!node_.IsMap()) fail(node_, prefix_.empty() ? "<root>" : prefix_, "expected a mapping of keys");
  if (auto p = key_problem(node_, known)) fail(p->at, name(p->key.c_str()), p->what);
}

void Section::fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  throw ConfigError(file_ + ":" + std::to_string(line_of(at)) + ": key '" + key + "': " + what);
}

double Section::read_number(const char* key, const YAML::Node& v, double lo, double hi, bool whole) const {
  const std::string range = "[" + plain(lo) + ", " + plain(hi) + "]";
  const std::string kind = whole ? "a whole number in " : "a number in ";
  if (!v.IsScalar()) fail(v, name(key), "expected " + kind + range);
  const std::string& text = v.Scalar();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x))
    fail(v, name(key), "'" + text + "' is not " + kind + range);
  if (whole && x != std::floor(x)) fail(v, name(key), plain(x) + " is not a whole number");
  if (!(x >= lo && x <= hi)) fail(v, name(key), plain(x) + " is outside " + range);
  return x;
}

void Section::number(const char* key, double& out, double lo, double hi) const {
  if (const YAML::Node v = node_[key]) out = read_number(key, v, lo, hi, false);
}
void Section::number(const char* key, float& out, double lo, double hi) const {
  if (const YAML::Node v = node_[key]) out = static_cast<float>(read_number(key, v, lo, hi, false));
}
void Section::integer(const char* key, long& out, long lo, long hi) const {
  if (const YAML::Node v = node_[key]) out = static_cast<long>(read_number(key, v, static_cast<double>(lo), static_cast<double>(hi), true));
}
void Section::integer(const char* key, int& out, long lo, long hi) const {
  long x = out;
  integer(key, x, lo, hi);
  out = static_cast<int>(x);
}
void Section::integer(const char* key, std::size_t& out, long lo, long hi) const {
  long x = static_cast<long>(out);
  integer(key, x, lo, hi);
  out = static_cast<std::size_t>(x);
}

std::optional<std::uint64_t> parse_seed(const std::string& text) {
  bool digits = !text.empty() && text.size() <= 20;
  for (char c : text) digits = digits && c >= '0' && c <= '9';
  if (!digits) return std::nullopt;
  errno = 0;
  const unsigned long long x = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return x;
}

void Section::seed(const char* key, std::uint64_t& out) const {
  const YAML::Node v = node_[key];
  if (!v) return;
  const std::string text = v.IsScalar() ? v.Scalar() : "";
  const auto seed = parse_seed(text);
  if (!seed) fail(v, name(key), "'" + text + "' is not " + kSeedRange);
  out = *seed;
}

void Section::boolean(const char* key, bool& out) const {
  const YAML::Node v = node_[key];
  if (!v) return;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) fail(v, name(key), "expected true or false");
}

// `v` as one of `allowed`, or a failure naming them all.
std::string Section::one_of(const char* key, const YAML::Node& v, std::initializer_list<const char*> allowed) const {
  std::string list;
  bool ok = false;
  for (const char* a : allowed) {
    list += (list.empty() ? "" : " | ") + std::string(a);
    ok = ok || (v.IsScalar() && v.Scalar() == a);
  }
  if (!ok) fail(v, name(key), "expected one of " + list);
  return v.Scalar();
}

void Section::text(const char* key, std::string& out, std::initializer_list<const char*> allowed) const {
  const YAML::Node v = node_[key];
  if (v) out = one_of(key, v, allowed);
}

void Section::texts(const char* key, std::vector<std::string>& out, int count_max, std::initializer_list<const char*> allowed) const {
  const YAML::Node v = node_[key];
  if (!v) return;
  if (!v.IsSequence() || v.size() < 1 || v.size() > static_cast<std::size_t>(count_max))
    fail(v, name(key), "expected a list of 1 to " + std::to_string(count_max) + " names");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < v.size(); ++i) names.push_back(one_of(key, v[i], allowed));
  out = std::move(names);
}

void Section::sizes(const char* key, std::vector<int>& out, int count_max, long lo, long hi) const {
  const YAML::Node v = node_[key];
  if (!v) return;
  if (!v.IsSequence() || v.size() < 1 || v.size() > static_cast<std::size_t>(count_max))
    fail(v, name(key), "expected a list of 1 to " + std::to_string(count_max) + " sizes");
  std::vector<int> sizes;
  for (std::size_t i = 0; i < v.size(); ++i)
    sizes.push_back(static_cast<int>(read_number(key, v[i], static_cast<double>(lo), static_cast<double>(hi), true)));
  out = std::move(sizes);
}

}  // namespace agv::config
