#include "agv/movers.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "agv/config_check.hpp"

namespace agv {

Status MoverConfig::validate() const {
  return check_in_range({{"movers.join", join, 0.01, 5.0},
                         {"movers.max_extent", max_extent, 0.01, 50.0},
                         {"movers.min_points", static_cast<double>(min_points), 1.0, 1000.0},
                         {"movers.gate", gate, 0.01, 10.0},
                         {"movers.smoothing", smoothing, 0.01, 1.0}});
}

MoverTracker::MoverTracker(int beams)
    : current_(static_cast<std::size_t>(std::max(beams, 1))), previous_(current_.size()), breaks_((current_.size() + 7) / 8 * 8, 0) {}

// Runs of consecutive returns no farther than `join` apart, kept where they
// have min_points returns and span at most max_extent. First, in a
// branch-free pass the compiler vectorizes, where a run breaks: between two
// returns farther apart than `join`, and on both sides of a beam without one
// (a NaN gap fails the test); then each run's centroid where it is kept.
void MoverTracker::cluster(const MoverConfig& cfg, std::span<const float> xs, std::span<const float> ys) {
  count_ = 0;
  const int n = static_cast<int>(std::min({xs.size(), ys.size(), current_.size()}));
  if (n == 0) return;
  const float join2 = static_cast<float>(cfg.join * cfg.join);
  const float* x = xs.data();
  const float* y = ys.data();
  std::uint8_t* breaks = breaks_.data();
  breaks[0] = 0;
#pragma omp simd
  for (int i = 1; i < n; ++i) {
    const float dx = x[i] - x[i - 1], dy = y[i] - y[i - 1];
    breaks[i] = !(dx * dx + dy * dy <= join2);
  }
  const double extent2 = cfg.max_extent * cfg.max_extent;
  const auto close = [&](int first, int end) {
    if (end - first < cfg.min_points || !std::isfinite(x[first]) || !std::isfinite(y[first])) return;  // (a lone NaN beam)
    if (norm2(Vec2{x[end - 1] - x[first], y[end - 1] - y[first]}) > extent2) return;
    float sx = 0.0f, sy = 0.0f;
#pragma omp simd reduction(+ : sx, sy)
    for (int i = first; i < end; ++i) sx += x[i], sy += y[i];
    current_[count_++] = Mover{(1.0 / (end - first)) * Vec2{sx, sy}, {}, 0};
  };
  // The breaks, eight beams at a time: most words of a scan hold none.
  int first = 0;
  for (int w = 0; w < n; w += 8) {
    std::uint64_t word;
    std::memcpy(&word, breaks + w, sizeof word);
    for (; word != 0; word &= word - 1) {
      const int i = w + std::countr_zero(word) / 8;
      if (i > 0 && i < n) close(first, i), first = i;
    }
  }
  close(first, n);
}

void MoverTracker::update(const MoverConfig& cfg, std::span<const float> xs, std::span<const float> ys, const FrameChange& change) {
  std::swap(current_, previous_);
  previous_count_ = count_;
  cluster(cfg, xs, ys);
  if (!(change.dt > 0.0f)) return;  // no usable previous scan: every cluster is new
  const double gate2 = cfg.gate * cfg.gate, per_second = 1.0 / change.dt;
  for (Mover& m : std::span(current_).first(count_)) {
    const Mover* match = nullptr;
    Vec2 was;
    double best = gate2;
    for (const Mover& p : std::span(previous_).first(previous_count_)) {
      const Vec2 q = change.apply(p.centroid);  // where it would be now, had it stood
      if (const double d2 = norm2(m.centroid - q); d2 <= best) best = d2, match = &p, was = q;
    }
    if (!match) continue;
    const Vec2 v = per_second * (m.centroid - was);
    m.velocity = match->matched > 0 ? cfg.smoothing * v + (1.0 - cfg.smoothing) * change.rotate(match->velocity) : v;
    m.matched = match->matched + 1;
  }
}

}  // namespace agv
