// How the functions of the contact law are compiled. Every one is a lane function: plain
// arithmetic on doubles, its choices written as conditional expressions (a ? b : c) with safe
// operands on the side not taken. In the scalar passes those are ordinary branches; inside the
// vectorised pair pass (-fno-trapping-math) the compiler turns them into selects, so one
// expression serves both and every lane performs the same correctly rounded operations in the
// same order as the scalar pass (bit-identical results; -ffp-contract=off on every caller).
//
// ENTRAIN_CONTACT_FN gives each function internal linkage and forces it inline: the pair pass is
// compiled once per ISA (baseline, AVX2, AVX-512) from the same sources, and a function with
// external linkage could have its AVX-512 copy picked by the linker for a baseline caller.
// Only builtins are called here (__builtin_sqrt, __builtin_fabs), no library templates.
#pragma once

#define ENTRAIN_CONTACT_FN [[gnu::always_inline]] static inline
