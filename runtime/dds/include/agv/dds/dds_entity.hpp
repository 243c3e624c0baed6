#pragma once
// RAII around Cyclone DDS entities (the C API): an Entity deletes its handle,
// and with it every child (a participant's topics, readers and writers).
// Factories return Result<>, with the DDS return code in the message.
#include <dds/dds.h>

#include <string>
#include <utility>

#include "agv/status.hpp"

namespace agv::dds {

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h) : h_(h) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) reset(), h_ = std::exchange(o.h_, 0);
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return h_; }
  explicit operator bool() const { return h_ > 0; }
  void reset() {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }

 private:
  dds_entity_t h_ = 0;
};

// A topic with the one reader or writer a link opens on it (topics.hpp
// opens them).
struct Endpoint {
  Entity topic, entity;
};

class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

inline Status dds_status(dds_return_t rc, const std::string& what) {
  if (rc >= 0) return Status::Ok();
  return {StatusCode::io_error, what + ": " + dds_strretcode(rc)};
}

inline Result<Entity> make_entity(dds_entity_t h, const std::string& what) {
  if (h < 0) return Status{StatusCode::io_error, what + ": " + dds_strretcode(h)};
  return Entity(h);
}

// Domain participant; the domain id comes from --domain, the configuration
// from CYCLONEDDS_URI as Cyclone reads it.
inline Result<Entity> make_participant(dds_domainid_t domain) {
  return make_entity(dds_create_participant(domain, nullptr, nullptr), "create participant on domain " + std::to_string(domain));
}

// A waitset that wakes on data for one reader, or when woken (to stop a
// reader thread).
class ReaderWaitset {
 public:
  static Result<ReaderWaitset> create(const Entity& participant, const Entity& reader) {
    ReaderWaitset w;
    auto ws = make_entity(dds_create_waitset(participant.get()), "create waitset");
    auto guard = make_entity(dds_create_guardcondition(participant.get()), "create guard condition");
    auto cond = make_entity(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "create read condition");
    if (!ws.ok()) return ws.status();
    if (!guard.ok()) return guard.status();
    if (!cond.ok()) return cond.status();
    w.waitset_ = std::move(ws).value();
    w.guard_ = std::move(guard).value();
    w.cond_ = std::move(cond).value();
    if (Status s = dds_status(dds_waitset_attach(w.waitset_.get(), w.cond_.get(), 0), "attach read condition"); !s.ok()) return s;
    if (Status s = dds_status(dds_waitset_attach(w.waitset_.get(), w.guard_.get(), 1), "attach guard condition"); !s.ok()) return s;
    return w;
  }
  void wait(dds_duration_t timeout) const { dds_waitset_wait(waitset_.get(), nullptr, 0, timeout); }
  void wake() const {
    if (guard_) dds_set_guardcondition(guard_.get(), true);
  }

 private:
  Entity waitset_, guard_, cond_;
};

}  // namespace agv::dds
