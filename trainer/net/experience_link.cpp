#include "net/experience_link.hpp"

#include <cmath>
#include <cstring>

namespace agv::net {

Result<std::unique_ptr<ExperiencePublisher>> ExperiencePublisher::create(dds_domainid_t domain, std::string worker_id, int S, int A,
                                                                         int batch) {
  std::unique_ptr<ExperiencePublisher> p(new ExperiencePublisher());
  auto part = dds::make_participant(domain);
  if (!part.ok()) return part.status();
  p->participant_ = std::move(part).value();
  auto topic = dds::make_topic(p->participant_, &agv_msg_ExperienceBatch_desc, dds::kExperienceTopic, dds::TopicKind::stream);
  if (!topic.ok()) return topic.status();
  p->topic_ = std::move(topic).value();
  auto w = dds::make_writer(p->participant_, p->topic_, dds::TopicKind::stream);
  if (!w.ok()) return w.status();
  p->writer_ = std::move(w).value();
  p->worker_id_ = std::move(worker_id);
  p->S_ = S, p->A_ = A, p->batch_ = batch;
  return p;
}

void ExperiencePublisher::insert(const learn::Transition& t) {
  rows_.insert(rows_.end(), t.s.begin(), t.s.end());
  rows_.insert(rows_.end(), t.a.begin(), t.a.end());
  rows_.push_back(t.r);
  rows_.insert(rows_.end(), t.s_next.begin(), t.s_next.end());
  rows_.push_back(t.terminal ? 0.0f : 1.0f);
  if (rows_.size() >= static_cast<std::size_t>(batch_) * (2 * S_ + A_ + 2)) (void)flush();
}

Status ExperiencePublisher::flush() {
  if (rows_.empty()) return Status::Ok();
  agv_msg_ExperienceBatch m{};
  std::strncpy(m.worker_id, worker_id_.c_str(), sizeof m.worker_id - 1);
  m.sequence_number = ++sequence_;
  m.state_size = static_cast<std::uint32_t>(S_);
  m.action_size = static_cast<std::uint32_t>(A_);
  m.count = static_cast<std::uint32_t>(rows_.size() / (2 * S_ + A_ + 2));
  m.model_version = model_version_;
  m.data._buffer = rows_.data();
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(rows_.size());
  m.data._release = false;
  const dds_return_t rc = dds_write(writer_.get(), &m);
  published_ += m.count;
  rows_.clear();
  return dds::dds_status(rc, "write experience batch");
}

Result<std::unique_ptr<ExperienceSubscriber>> ExperienceSubscriber::start(dds_domainid_t domain, int S, int A, Handler on_rows) {
  std::unique_ptr<ExperienceSubscriber> s(new ExperienceSubscriber());
  s->S_ = S, s->A_ = A, s->on_rows_ = std::move(on_rows);
  auto part = dds::make_participant(domain);
  if (!part.ok()) return part.status();
  s->participant_ = std::move(part).value();
  auto topic = dds::make_topic(s->participant_, &agv_msg_ExperienceBatch_desc, dds::kExperienceTopic, dds::TopicKind::stream);
  if (!topic.ok()) return topic.status();
  s->topic_ = std::move(topic).value();
  auto r = dds::make_reader(s->participant_, s->topic_, dds::TopicKind::stream);
  if (!r.ok()) return r.status();
  s->reader_ = std::move(r).value();
  auto ws = dds::ReaderWaitset::create(s->participant_, s->reader_);
  if (!ws.ok()) return ws.status();
  s->waitset_ = std::move(ws).value();
  s->thread_ = std::thread([p = s.get()] { p->loop(); });
  return s;
}

ExperienceSubscriber::~ExperienceSubscriber() {
  stop_.store(true);
  waitset_.wake();
  if (thread_.joinable()) thread_.join();
}

void ExperienceSubscriber::loop() {
  const std::size_t stride = static_cast<std::size_t>(2 * S_ + A_ + 2);
  while (!stop_.load()) {
    waitset_.wait(DDS_MSECS(200));
    void* samples[8] = {};
    dds_sample_info_t infos[8];
    const int n = dds_take(reader_.get(), samples, infos, 8, 8);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& b = *static_cast<const agv_msg_ExperienceBatch*>(samples[i]);
      // Refuse batches of another shape, or with anything non-finite.
      bool ok = static_cast<int>(b.state_size) == S_ && static_cast<int>(b.action_size) == A_ &&
                b.data._length == static_cast<std::uint64_t>(b.count) * stride;
      for (std::uint32_t k = 0; ok && k < b.data._length; ++k) ok = std::isfinite(b.data._buffer[k]);
      if (!ok) {
        refused_.fetch_add(1);
        continue;
      }
      on_rows_({b.data._buffer, b.data._length}, b.count);
      received_.fetch_add(b.count);
    }
    if (n > 0) dds_return_loan(reader_.get(), samples, n);
  }
}

}  // namespace agv::net
