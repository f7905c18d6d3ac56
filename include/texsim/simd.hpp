// The SIMD target the stages' lane code runs on. texsim is one binary with the lane code
// compiled for each of Highway's x86 targets (SSE4, AVX2, AVX3 = AVX-512 F/BW/DQ/VL) and the
// portable EMU128; at start Highway picks the best the CPU has. The bits never depend on the
// target: every target runs the same integer arithmetic.
//
// Forced by the environment variable TEXSIM_SIMD=NAME or `texsim --simd NAME` (NAME as
// simd_targets() lists it, case-insensitive; "avx512" means AVX3).
#pragma once

#include <string>
#include <vector>

namespace texsim {

// The target the lane code runs on now, by Highway's name ("AVX3", "AVX2", "SSE4", "EMU128").
std::string simd_target();
// The targets compiled into this binary that this CPU runs, best first.
std::vector<std::string> simd_targets();
// The same joined by ", ".
std::string simd_target_list();
// Makes `name` the target from now on (every thread); throws InputError naming it when the
// binary or the CPU lacks it. An empty name returns to Highway's own choice.
void force_simd_target(const std::string& name);
// force_simd_target(TEXSIM_SIMD) when the variable is set; `texsim` calls it at start.
void apply_simd_environment();

} // namespace texsim
