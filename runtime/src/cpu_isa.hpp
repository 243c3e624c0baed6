#pragma once
// The instruction sets the runtime's hot loops have code for, and which of
// them this process uses: the CPU's, found at run time (one binary runs on
// AVX2-only vehicle computers and uses AVX-512 where the CPU has it), capped
// by the environment variable AGV_MAX_CPU_ISA (after oneDNN's
// DNNL_MAX_CPU_ISA): "avx512" (no cap), "avx2" or "portable". With the cap a
// workstation runs what a vehicle computer without AVX-512 will, and a tool
// that cannot run AVX-512 code (valgrind) can follow a decision.
#include "agv/status.hpp"

namespace agv {

enum class CpuIsa { portable, avx2, avx512 };
const char* to_string(CpuIsa isa);

// The cap a value of AGV_MAX_CPU_ISA names: avx512 for none (null or empty),
// an error naming the value for anything else unknown.
Result<CpuIsa> parse_cpu_isa_cap(const char* value);
// The cap of this process (AGV_MAX_CPU_ISA, read once).
const Result<CpuIsa>& max_cpu_isa();
// Whether the CPU has `isa` (AVX-512: F, VL, DQ and BW; AVX2: with FMA) and
// the cap allows it. An invalid cap allows portable code only: model loading
// reports it (matvec_isa), the state build runs on regardless.
bool cpu_runs(CpuIsa isa);

}  // namespace agv
