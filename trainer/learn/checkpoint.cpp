#include "learn/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "files/atomic_file.hpp"

namespace agv::learn {
namespace {

constexpr char kMagic[8] = {'A', 'G', 'V', 'C', 'K', 'P', 'T', '1'};

class Writer {
 public:
  template <typename T>
  void pod(const T& v) { buf_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void floats(const float* p, std::size_t n) {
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
  void floats(float* p, std::size_t expected) {
    if (count(1ULL << 32) != expected) throw std::runtime_error("size mismatch");
    need(expected * sizeof(float));
    std::memcpy(p, buf_.data() + pos_, expected * sizeof(float));
    pos_ += expected * sizeof(float);
  }
  std::string str() {
    const std::uint64_t n = count(1 << 20);
    need(n);
    std::string s(buf_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <typename M>
  void matrix(M& m) {  // shapes must equal the live network's
    std::int64_t r, c;
    pod(r);
    pod(c);
    if (r != m.rows() || c != m.cols()) throw std::runtime_error("network shape differs");
    floats(m.data(), static_cast<std::size_t>(m.size()));
  }
  void mlp(Mlp& net) {
    if (count(64) != net.layers().size()) throw std::runtime_error("layer count differs");
    for (Layer& L : net.layers()) matrix(L.W), matrix(L.b);
  }
  void adam(Adam& a) {
    pod(a.t());
    for (auto* v : {&a.m_w(), &a.v_w()})
      for (auto& m : *v) matrix(m);
    for (auto* v : {&a.m_b(), &a.v_b()})
      for (auto& m : *v) matrix(m);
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
  for (char c : kMagic) w.pod(c);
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
  return files::write_file_atomic(path, w.bytes());
}

Status read_checkpoint(const std::string& path, DdpgLearner& learner, CheckpointData& d) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {StatusCode::io_error, "cannot open checkpoint '" + path + "'"};
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  try {
    Reader r(bytes);
    char magic[8];
    for (char& c : magic) r.pod(c);
    if (std::memcmp(magic, kMagic, 8) != 0) return {StatusCode::parse_error, path + ": not an agv checkpoint"};
    const std::string config = r.str();
    if (config != d.config) return {StatusCode::mismatch, path + ": written by a run with another configuration"};
    r.pod(d.counters);
    d.rng_states.resize(r.count(4096));
    for (std::uint64_t& s : d.rng_states) r.pod(s);
    const DdpgLearner::State s = learner.state();
    for (Mlp* net : {s.actor, s.actor_target, s.critic1, s.critic1_target, s.critic2, s.critic2_target}) r.mlp(*net);
    for (Adam* a : {s.actor_opt, s.critic1_opt, s.critic2_opt}) r.adam(*a);
    r.pod(*s.updates);
    std::uint8_t has_replay = 0;
    r.pod(has_replay);
    d.has_replay = has_replay != 0;
    if (d.has_replay) {
      r.pod(d.replay_inserted);
      d.replay.resize(d.replay.size());  // caller sized it to the buffer's storage
      r.floats(d.replay.data(), d.replay.size());
    }
  } catch (const std::exception& e) {
    return {StatusCode::parse_error, path + ": corrupt checkpoint (" + e.what() + ")"};
  }
  return Status::Ok();
}

}  // namespace agv::learn
