#include "net/experience_link.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace agv::net {

Result<std::unique_ptr<ExperiencePublisher>> ExperiencePublisher::create(dds_domainid_t domain, std::string worker_id, int S, int A,
                                                                         int batch, std::shared_ptr<const dds::Ed25519Key> key) {
  std::unique_ptr<ExperiencePublisher> p(new ExperiencePublisher());
  AGV_ASSIGN_OR_RETURN(p->participant_, dds::make_participant(domain));
  auto w = dds::open_endpoint(p->participant_, &agv_msg_ExperienceBatch_desc, dds::kExperienceTopic, dds::TopicKind::stream,
                              dds::Role::writer);
  if (!w.ok()) return w.status();
  p->writer_ = std::move(w).value();
  p->worker_id_ = std::move(worker_id);
  p->layout_ = {S, A};
  p->batch_ = batch;
  p->key_ = std::move(key);
  return p;
}

void ExperiencePublisher::insert(const learn::Transition& t) {
  const std::size_t at = rows_.size();
  rows_.resize(at + layout_.stride());
  layout_.write(t, rows_.data() + at);
  if (rows_.size() >= static_cast<std::size_t>(batch_) * layout_.stride()) (void)flush();
}

Status ExperiencePublisher::flush() {
  if (rows_.empty()) return Status::Ok();
  agv_msg_ExperienceBatch m{};
  std::strncpy(m.worker_id, worker_id_.c_str(), sizeof m.worker_id - 1);
  m.sequence_number = ++sequence_;
  m.state_size = static_cast<std::uint32_t>(layout_.S);
  m.action_size = static_cast<std::uint32_t>(layout_.A);
  m.count = static_cast<std::uint32_t>(rows_.size() / layout_.stride());
  m.model_version = model_version_;
  m.data._buffer = rows_.data();
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(rows_.size());
  m.data._release = false;
  if (key_) {
    BatchView v{worker_id_, m.sequence_number, m.model_version, m.state_size, m.action_size, m.count, rows_, key_->key_id(), {}};
    auto sig = key_->sign(dds::as_bytes(experience_signed_bytes(v)));
    if (!sig.ok()) return sig.status();
    std::strncpy(m.key_id, v.key_id.c_str(), sizeof m.key_id - 1);
    std::memcpy(m.signature, sig->data(), sig->size());
  }
  const dds_return_t rc = dds_write(writer_.entity.get(), &m);
  published_ += m.count;
  rows_.clear();
  return dds::dds_status(rc, "write experience batch");
}

Result<std::unique_ptr<ExperienceSubscriber>> ExperienceSubscriber::start(dds_domainid_t domain, ExperienceLimits limits,
                                                                         std::function<bool(std::uint32_t)> take_room, Handler on_rows) {
  std::unique_ptr<ExperienceSubscriber> s(new ExperienceSubscriber());
  s->guard_ = std::make_unique<ExperienceGuard>(std::move(limits));
  s->take_room_ = std::move(take_room);
  s->on_rows_ = std::move(on_rows);
  AGV_ASSIGN_OR_RETURN(s->participant_, dds::make_participant(domain));
  auto r = dds::open_endpoint(s->participant_, &agv_msg_ExperienceBatch_desc, dds::kExperienceTopic, dds::TopicKind::stream,
                              dds::Role::reader);
  if (!r.ok()) return r.status();
  s->reader_ = std::move(r).value();
  AGV_ASSIGN_OR_RETURN(s->waitset_, dds::ReaderWaitset::create(s->participant_, s->reader_.entity));
  s->thread_ = std::thread([p = s.get()] { p->loop(); });
  return s;
}

ExperienceSubscriber::~ExperienceSubscriber() {
  stop_.store(true);
  waitset_.wake();
  if (thread_.joinable()) thread_.join();
}

void ExperienceSubscriber::loop() {
  while (!stop_.load()) {
    waitset_.wait(DDS_MSECS(200));
    dds::take_each<agv_msg_ExperienceBatch>(reader_.entity, [this](const agv_msg_ExperienceBatch& b) { handle(b); });
  }
}

void ExperienceSubscriber::handle(const agv_msg_ExperienceBatch& b) {
  BatchView v{dds::wire_text(b.worker_id), b.sequence_number, b.model_version, b.state_size, b.action_size, b.count,
              {b.data._buffer, b.data._length}, dds::wire_text(b.key_id), {}};
  std::memcpy(v.signature.data(), b.signature, v.signature.size());
  Admission a;
  std::string dropped_why;
  {
    std::lock_guard<std::mutex> lock(guard_mu_);
    const bool was_dropped = guard_->workers().count(v.worker_id) && guard_->workers().at(v.worker_id).dropped;
    a = guard_->admit(v, take_room_, std::chrono::steady_clock::now());
    const WorkerRecord& w = guard_->workers().at(v.worker_id);
    if (!was_dropped && w.dropped) dropped_why = w.why;
  }
  if (!dropped_why.empty()) std::fprintf(stderr, "\n[train] remote worker '%s' dropped: %s\n", v.worker_id.c_str(), dropped_why.c_str());
  if (a == Admission::refuse) {
    refused_.fetch_add(1);
    return;
  }
  if (a == Admission::throttle) {
    throttled_.fetch_add(1);
    return;
  }
  on_rows_(v.data, b.count);
  received_.fetch_add(b.count);
}

std::map<std::string, WorkerRecord> ExperienceSubscriber::workers() const {
  std::lock_guard<std::mutex> lock(guard_mu_);
  return guard_->workers();
}

}  // namespace agv::net
