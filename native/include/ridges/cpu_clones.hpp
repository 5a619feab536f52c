// RIDGES_CPU_CLONES before a hot numeric function compiles it twice, for x86-64-v3 (AVX2 + FMA,
// every x86 CPU since 2013-2015) and for the baseline the package is built for, and picks one
// when the library loads (GCC's target_clones, an ELF ifunc). The binary stays portable; the
// kernels whose loops are short fixed-size dot products (the fit's basis contractions) run about
// twice as fast. Elsewhere (clang, MSVC, non-x86, non-ELF) it is empty.
#pragma once

// RIDGES_NO_CPU_CLONES builds the baseline alone (tests/CMakeLists.txt: the fit kernel's
// baseline is tested on machines whose CPUs would always pick the AVX2 clone).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__) && \
    !defined(RIDGES_NO_CPU_CLONES)
#define RIDGES_CPU_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define RIDGES_CPU_CLONES
#endif
