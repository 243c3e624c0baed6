#include "cpu_isa.hpp"

#include <array>
#include <cstdlib>
#include <string>

namespace agv {
namespace {

bool cpu_has(CpuIsa isa) {
#if defined(__x86_64__)
  switch (isa) {
    case CpuIsa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512bw");
    case CpuIsa::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case CpuIsa::portable: return true;
  }
  return false;
#else
  return isa == CpuIsa::portable;
#endif
}

}  // namespace

const char* to_string(CpuIsa isa) {
  switch (isa) {
    case CpuIsa::avx512: return "avx512";
    case CpuIsa::avx2: return "avx2";
    case CpuIsa::portable: return "portable";
  }
  return "unknown";
}

Result<CpuIsa> parse_cpu_isa_cap(const char* value) {
  if (value == nullptr || *value == '\0') return CpuIsa::avx512;
  for (CpuIsa isa : {CpuIsa::avx512, CpuIsa::avx2, CpuIsa::portable})
    if (std::string(value) == to_string(isa)) return isa;
  return Status{StatusCode::invalid_argument,
                std::string("AGV_MAX_CPU_ISA '") + value + "': expected avx512, avx2 or portable (or unset: no cap)"};
}

const Result<CpuIsa>& max_cpu_isa() {
  static const Result<CpuIsa> cap = parse_cpu_isa_cap(std::getenv("AGV_MAX_CPU_ISA"));
  return cap;
}

bool cpu_runs(CpuIsa isa) {
  // Worked out once: the hot loops ask at every call.
  static const std::array<bool, 3> runs = [] {
    const Result<CpuIsa>& cap = max_cpu_isa();
    const int limit = static_cast<int>(cap.ok() ? *cap : CpuIsa::portable);
    std::array<bool, 3> r{};
    for (CpuIsa i : {CpuIsa::portable, CpuIsa::avx2, CpuIsa::avx512}) r[static_cast<int>(i)] = static_cast<int>(i) <= limit && cpu_has(i);
    return r;
  }();
  return runs[static_cast<int>(isa)];
}

}  // namespace agv
