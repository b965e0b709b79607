// The baseline kernels: SSE2 (every x86-64), 4 lanes, no FMA; and their scalar twin.
#define GZ_ISA sse2
#define GZ_ISA_FMA 0
#include "pipeline/kernels_isa.inl"
