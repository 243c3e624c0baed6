#include "net/experience_link.hpp"

#include <cmath>
#include <cstring>

namespace agv::net {

Result<std::unique_ptr<ExperiencePublisher>> ExperiencePublisher::create(dds_domainid_t domain, std::string worker_id, int S, int A,
                                                                         int batch) {
  std::unique_ptr<ExperiencePublisher> p(new ExperiencePublisher());
  AGV_ASSIGN_OR_RETURN(p->participant_, dds::make_participant(domain));
  auto w = dds::open_endpoint(p->participant_, &agv_msg_ExperienceBatch_desc, dds::kExperienceTopic, dds::TopicKind::stream,
                              dds::Role::writer);
  if (!w.ok()) return w.status();
  p->writer_ = std::move(w).value();
  p->worker_id_ = std::move(worker_id);
  p->layout_ = {S, A};
  p->batch_ = batch;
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
  const dds_return_t rc = dds_write(writer_.entity.get(), &m);
  published_ += m.count;
  rows_.clear();
  return dds::dds_status(rc, "write experience batch");
}

Result<std::unique_ptr<ExperienceSubscriber>> ExperienceSubscriber::start(dds_domainid_t domain, int S, int A, Handler on_rows) {
  std::unique_ptr<ExperienceSubscriber> s(new ExperienceSubscriber());
  s->layout_ = {S, A};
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
  // Refuse batches of another shape, or with anything non-finite.
  bool ok = static_cast<int>(b.state_size) == layout_.S && static_cast<int>(b.action_size) == layout_.A &&
            b.data._length == static_cast<std::uint64_t>(b.count) * layout_.stride();
  for (std::uint32_t k = 0; ok && k < b.data._length; ++k) ok = std::isfinite(b.data._buffer[k]);
  if (!ok) {
    refused_.fetch_add(1);
    return;
  }
  on_rows_({b.data._buffer, b.data._length}, b.count);
  received_.fetch_add(b.count);
}

}  // namespace agv::net
