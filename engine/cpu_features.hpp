#pragma once
// Which vector paths this CPU runs: checked once at run time, so one binary
// (built without -march) uses AVX-512 where the node has it.

namespace jamfarm {

inline bool cpu_has_avx512() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

}  // namespace jamfarm
