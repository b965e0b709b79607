// The math probe at the sse2 level (no ISA flags; see math_probe.h).
#define GZ_ISA mathprobe_sse2
#define GZ_ISA_FMA 0
#define GZ_PROBE baselineProbe
#define GZ_PROBE_ISA Isa::Baseline
#include "math_probe.inl"
