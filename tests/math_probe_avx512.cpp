// The math probe at the avx512 level (-mavx2 -mfma -mavx512f; see math_probe.h).
#define GZ_ISA mathprobe_avx512
#define GZ_ISA_FMA 1
#define GZ_ISA_AVX512 1
#define GZ_PROBE avx512Probe
#define GZ_PROBE_ISA Isa::Avx512
#include "math_probe.inl"
