#pragma once
// The action A = [R_min, rho, n, k, stop] of the paper's section 3.2, decoded
// from the actor's outputs. One function, shared by the runtime and the
// trainer, so that both read a network's outputs the same way.
//
// The actor emits values in [-1, 1] (tanh); each is mapped linearly:
//   out[0] -> R_min in [r_min_lo, r_min_hi]
//   out[1] -> rho   in [rho_lo, rho_hi]
//   out[2] -> n     index into n_choices (only when there is more than one)
//   next   -> k     index into the family 0..n-1 (rounded to nearest)
//   last   -> stop  when above stop_threshold
// Values outside [-1, 1] are clamped; a non-finite value means stop.
#include <span>
#include <string>
#include <vector>

#include "agv/tentacles.hpp"

namespace agv {

struct ActionDecodeConfig {
  double r_min_lo = 0.5, r_min_hi = 1.5;  // [m]
  double rho_lo = 1.3, rho_hi = 2.0;
  std::vector<int> n_choices{15};         // odd counts; one entry = fixed n
  double stop_threshold = 0.75;
  double speed = 0.5;                     // cruise speed v [m/s]

  Status validate() const;
  int size() const { return n_choices.size() > 1 ? 5 : 4; }
  std::string describe() const;  // canonical text, for model metadata
};

struct Action {
  TentacleFamily family;
  int k = 0;
  bool stop = false;
  double curvature = 0.0;  // of tentacle k [1/m]
  double speed = 0.0;      // 0 when stopped [m/s]
};

// `out` must hold cfg.size() values.
Action decode_action(std::span<const float> out, const ActionDecodeConfig& cfg);

// Inverse for one family member: the actor output that decodes to tentacle k
// of the family (R_min, rho, n) with the given stop flag. Used by scripted
// policies and tests; decode_action(encode_action(...)) round-trips.
void encode_action(const TentacleFamily& family, int k, bool stop, const ActionDecodeConfig& cfg,
                   std::span<float> out);

}  // namespace agv
