#include "cpu_isa.hpp"

#include <gtest/gtest.h>

namespace agv {
namespace {

TEST(CpuIsaCap, UnsetOrEmptyIsNoCapAndEachNameIsItsLevel) {
  EXPECT_EQ(*parse_cpu_isa_cap(nullptr), CpuIsa::avx512);
  EXPECT_EQ(*parse_cpu_isa_cap(""), CpuIsa::avx512);
  for (CpuIsa isa : {CpuIsa::avx512, CpuIsa::avx2, CpuIsa::portable}) EXPECT_EQ(*parse_cpu_isa_cap(to_string(isa)), isa);
}

TEST(CpuIsaCap, ATypoIsAnErrorThatNamesItAndTheChoices) {
  for (const char* typo : {"avx3", "AVX2", "avx2 ", "auto"}) {
    const Result<CpuIsa> cap = parse_cpu_isa_cap(typo);
    ASSERT_FALSE(cap.ok()) << typo;
    EXPECT_NE(cap.status().message().find(std::string("'") + typo + "'"), std::string::npos) << cap.status().message();
    EXPECT_NE(cap.status().message().find("avx512, avx2 or portable"), std::string::npos);
  }
}

TEST(CpuIsaCap, PortableCodeAlwaysRuns) { EXPECT_TRUE(cpu_runs(CpuIsa::portable)); }

}  // namespace
}  // namespace agv
