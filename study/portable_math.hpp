// exp and log computed from IEEE-754 basic operations only (+ - * /, floor,
// frexp, ldexp), so that they give the same bits on every IEEE-754 machine.
// The C library's exp/log/pow are accurate but not the same everywhere (glibc
// picks an FMA variant at run time on some CPUs; other libms differ in the
// last bit). The sampler's log10 scale uses these; accuracy is a few ulps,
// ample for placing a sample (tests/study/portable_math_test.cpp measures it).
// Compile with -ffp-contract=off (study/CMakeLists.txt does).
#pragma once

namespace vivfarm::study {

// e^x for finite x; overflows to +inf and underflows to 0 as IEEE arithmetic does.
double portable_exp(double x);

// ln x for finite x > 0.
double portable_log(double x);

}  // namespace vivfarm::study
