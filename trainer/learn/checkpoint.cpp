#include "learn/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "files/atomic_file.hpp"
#include "files/crc32c.hpp"

namespace agv::learn {
namespace {

// Layout: a fixed header, then the payload it describes.
//   magic "AGVCKPT2" | u32 format version | u32 CRC-32C of the payload |
//   u64 FNV-1a hash of the run's config | u64 payload size | payload
// The size is checked against the file before anything is read, the
// checksum before anything is parsed, and every float once parsed.
constexpr char kMagic[8] = {'A', 'G', 'V', 'C', 'K', 'P', 'T', '2'};
constexpr char kMagicV1[8] = {'A', 'G', 'V', 'C', 'K', 'P', 'T', '1'};
constexpr std::uint32_t kFormatVersion = 2;
constexpr std::size_t kHeaderSize = 8 + 4 + 4 + 8 + 8;

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

class Writer {
 public:
  template <typename T>
  void pod(const T& v) { buf_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void floats(const float* p, std::size_t n) {  // count, then the values
    pod(static_cast<std::uint64_t>(n));
    buf_.append(reinterpret_cast<const char*>(p), n * sizeof(float));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    buf_ += s;
  }
  void matrix(const Eigen::MatrixXf& m) {
    pod(static_cast<std::int64_t>(m.rows()));
    pod(static_cast<std::int64_t>(m.cols()));
    floats(m.data(), static_cast<std::size_t>(m.size()));
  }
  void mlp(const Mlp& net) {
    pod(static_cast<std::uint64_t>(net.layers().size()));
    for (const Layer& L : net.layers()) matrix(L.W), matrix(L.b);
  }
  void adam(Adam& a) {
    pod(a.t());
    for (auto* v : {&a.m_w(), &a.v_w()})
      for (const auto& m : *v) matrix(m);
    for (auto* v : {&a.m_b(), &a.v_b()})
      for (const auto& m : *v) matrix(m);
  }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : buf_(bytes) {}
  template <typename T>
  void pod(T& v) {
    need(sizeof v);
    std::memcpy(&v, buf_.data() + pos_, sizeof v);
    pos_ += sizeof v;
  }
  std::uint64_t count(std::uint64_t limit) {
    std::uint64_t n;
    pod(n);
    if (n > limit) throw std::runtime_error("implausible size");
    return n;
  }
  void floats(float* p, std::size_t expected, const char* what) {
    if (count(1ULL << 40) != expected) throw std::runtime_error(std::string(what) + ": size differs");
    need(expected * sizeof(float));
    std::memcpy(p, buf_.data() + pos_, expected * sizeof(float));
    pos_ += expected * sizeof(float);
    for (std::size_t i = 0; i < expected; ++i)
      if (!std::isfinite(p[i])) throw std::runtime_error(std::string("a non-finite value in ") + what);
  }
  bool at_end() const { return pos_ == buf_.size(); }
  std::string str() {
    const std::uint64_t n = count(1 << 20);
    need(n);
    std::string s(buf_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <typename M>
  void matrix(M& m, const char* what) {  // shapes must equal the live network's
    std::int64_t r, c;
    pod(r);
    pod(c);
    if (r != m.rows() || c != m.cols()) throw std::runtime_error(std::string(what) + ": network shape differs");
    floats(m.data(), static_cast<std::size_t>(m.size()), what);
  }
  void mlp(Mlp& net, const char* what) {
    if (count(64) != net.layers().size()) throw std::runtime_error(std::string(what) + ": layer count differs");
    for (Layer& L : net.layers()) matrix(L.W, what), matrix(L.b, what);
  }
  void adam(Adam& a, const char* what) {
    pod(a.t());
    if (a.t() < 0) throw std::runtime_error(std::string(what) + ": negative step count");
    for (auto* v : {&a.m_w(), &a.v_w()})
      for (auto& m : *v) matrix(m, what);
    for (auto* v : {&a.m_b(), &a.v_b()})
      for (auto& m : *v) matrix(m, what);
  }

 private:
  void need(std::size_t n) {
    if (pos_ + n > buf_.size()) throw std::runtime_error("truncated");
  }
  std::string_view buf_;  // the caller keeps the bytes alive
  std::size_t pos_ = 0;
};

}  // namespace

Status write_checkpoint(const std::string& path, DdpgLearner& learner, const CheckpointData& d) {
  Writer w;
  w.str(d.config);
  w.pod(d.counters);
  w.pod(static_cast<std::uint64_t>(d.rng_states.size()));
  for (std::uint64_t s : d.rng_states) w.pod(s);
  const DdpgLearner::State s = learner.state();
  for (const Mlp* net : {s.actor, s.actor_target, s.critic1, s.critic1_target, s.critic2, s.critic2_target}) w.mlp(*net);
  for (Adam* a : {s.actor_opt, s.critic1_opt, s.critic2_opt}) w.adam(*a);
  w.pod(*s.updates);
  w.pod(static_cast<std::uint8_t>(d.has_replay));
  if (d.has_replay) {
    w.pod(d.replay_inserted);
    w.floats(d.replay.data(), d.replay.size());
  }
  Writer header;
  for (char c : kMagic) header.pod(c);
  header.pod(kFormatVersion);
  header.pod(files::crc32c(w.bytes()));
  header.pod(fnv1a(d.config));
  header.pod(static_cast<std::uint64_t>(w.bytes().size()));
  return files::write_file_atomic(path, header.bytes() + w.bytes());
}

namespace {

// The counters must make sense together: a corrupt but checksummed file
// (written by a bug) must not deadlock or freeze the run.
void check_counters(const CheckpointData& d, long learner_updates) {
  const CheckpointCounters& c = d.counters;
  if (c.updates < 0 || c.episodes < 0 || c.exports < 0) throw std::runtime_error("a negative counter");
  if (c.updates != learner_updates) throw std::runtime_error("update counters disagree");
  if (!(c.best_success >= -1.0 && c.best_success <= 1.0)) throw std::runtime_error("best validation success outside [-1, 1]");
  for (std::size_t g = 0; g + 4 <= d.rng_states.size(); g += 4)
    if ((d.rng_states[g] | d.rng_states[g + 1] | d.rng_states[g + 2] | d.rng_states[g + 3]) == 0)
      throw std::runtime_error("an all-zero random generator state");
}

}  // namespace

Status read_checkpoint(const std::string& path, DdpgLearner& learner, CheckpointData& d) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {StatusCode::io_error, path + ": not a regular file"};
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return {StatusCode::io_error, "cannot read checkpoint '" + path + "': " + ec.message()};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {StatusCode::io_error, "cannot open checkpoint '" + path + "'"};
  char head[kHeaderSize];
  if (size < kHeaderSize || !in.read(head, kHeaderSize)) return {StatusCode::parse_error, path + ": not an agv checkpoint (too short)"};
  if (std::memcmp(head, kMagicV1, 8) == 0)
    return {StatusCode::parse_error, path + ": a format-1 checkpoint (no checksum) from an older agv; start a new run"};
  if (std::memcmp(head, kMagic, 8) != 0) return {StatusCode::parse_error, path + ": not an agv checkpoint"};
  std::uint32_t version, crc;
  std::uint64_t config_hash, payload_size;
  std::memcpy(&version, head + 8, 4);
  std::memcpy(&crc, head + 12, 4);
  std::memcpy(&config_hash, head + 16, 8);
  std::memcpy(&payload_size, head + 24, 8);
  if (version != kFormatVersion)
    return {StatusCode::parse_error, path + ": checkpoint format " + std::to_string(version) + ", this agv reads " + std::to_string(kFormatVersion)};
  if (config_hash != fnv1a(d.config)) return {StatusCode::mismatch, path + ": written by a run with another configuration"};
  if (payload_size != size - kHeaderSize)
    return {StatusCode::parse_error, path + ": the header announces " + std::to_string(payload_size) + " payload bytes, the file holds " +
                                         std::to_string(size - kHeaderSize) + " (truncated, or bytes appended)"};
  std::string bytes(payload_size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(payload_size))) return {StatusCode::io_error, "cannot read checkpoint '" + path + "'"};
  if (files::crc32c(bytes) != crc) return {StatusCode::parse_error, path + ": checksum mismatch (the file is corrupt)"};
  try {
    Reader r(bytes);
    if (r.str() != d.config) return {StatusCode::mismatch, path + ": written by a run with another configuration"};
    r.pod(d.counters);
    d.rng_states.resize(r.count(4096));
    for (std::uint64_t& s : d.rng_states) r.pod(s);
    const DdpgLearner::State s = learner.state();
    const struct {
      Mlp* net;
      const char* name;
    } nets[] = {{s.actor, "actor"},     {s.actor_target, "actor target"},     {s.critic1, "critic 1"},
                {s.critic1_target, "critic 1 target"}, {s.critic2, "critic 2"}, {s.critic2_target, "critic 2 target"}};
    for (const auto& n : nets) r.mlp(*n.net, n.name);
    r.adam(*s.actor_opt, "actor optimizer");
    r.adam(*s.critic1_opt, "critic 1 optimizer");
    r.adam(*s.critic2_opt, "critic 2 optimizer");
    r.pod(*s.updates);
    std::uint8_t has_replay = 0;
    r.pod(has_replay);
    d.has_replay = has_replay != 0;
    if (d.has_replay) {
      r.pod(d.replay_inserted);
      r.floats(d.replay.data(), d.replay.size(), "replay buffer");  // the caller sized it to the buffer's storage
    }
    if (!r.at_end()) throw std::runtime_error("bytes after the payload");
    check_counters(d, *s.updates);
  } catch (const std::exception& e) {
    return {StatusCode::parse_error, path + ": corrupt checkpoint (" + e.what() + ")"};
  }
  return Status::Ok();
}

}  // namespace agv::learn
