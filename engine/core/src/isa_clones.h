// Internal to the core: per-function instruction-set clones for the
// per-frame loops that stand alone (no helpers of their own), such as the
// area kernel. The library is built for baseline x86-64 so that it runs on
// any x86-64 machine; such a loop is compiled three times (baseline,
// x86-64-v3 with AVX2 and FMA, x86-64-v4 with AVX-512) and the loader picks
// the best one the CPU has (GCC function multiversioning, an ifunc).
// Elsewhere the attribute is empty. (connect_kernels.cpp, whose kernels have
// helpers, does the same with a target region per instruction set.)
//
// The files holding such loops are compiled with -ffp-contract=off
// (engine/core/CMakeLists.txt): every clone then rounds every operation the
// same way as the baseline build, so all clones give the same bits.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12 && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define GREGFOLD_ISA_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define GREGFOLD_ISA_CLONES
#endif
