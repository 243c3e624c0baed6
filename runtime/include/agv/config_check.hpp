#pragma once
// Range checks for the vehicle's tuning values (PlannerConfig and the
// configs inside it), so that a typo is refused by Planner::create with the
// value's name rather than driving on it: a back-up speed of 0 would back up
// for ever, a rear memory period of 0 would allocate without bound.
#include <initializer_list>
#include <string_view>

#include "agv/status.hpp"

namespace agv {

// Ok when `value` is finite and within [lo, hi]; else invalid_argument
// naming it: "back_up.escape_speed 0 is outside [0.01, 2]".
Status check_in_range(std::string_view name, double value, double lo, double hi);

struct RangeCheck {
  std::string_view name;
  double value, lo, hi;
};
// The first of `checks` that fails, else Ok.
Status check_in_range(std::initializer_list<RangeCheck> checks);

}  // namespace agv
