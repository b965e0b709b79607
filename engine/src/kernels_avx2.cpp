// The kernels for AVX2 + FMA, 8 lanes (and their scalar twin, built with the same flags).
// The only source built with -mavx2 -mfma.
#define GZ_ISA avx2
#define GZ_ISA_FMA 1
#include "kernels_isa.inl"
