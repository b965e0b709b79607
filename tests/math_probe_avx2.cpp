// The math probe at the avx2 level (-mavx2 -mfma; see math_probe.h).
#define GZ_ISA mathprobe_avx2
#define GZ_ISA_FMA 1
#define GZ_PROBE avx2Probe
#define GZ_PROBE_ISA Isa::Avx2
#include "math_probe.inl"
