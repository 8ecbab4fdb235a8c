#pragma once
// The instruction set a ray caster translation unit is compiled for. On x86-64 the ray
// caster (ray_caster.cpp, local_modes.cpp and the grid and local mode headers) is
// compiled twice: for the baseline (SSE2) and for x86-64-v3 (AVX2, FMA, BMI2), about a
// tenth faster. Each copy lives in its own namespace, so that at link time no function
// of one can stand in for the other's, and render() picks one per CPU
// (renderer.cpp). The build checks that the x86-64-v3 objects define nothing outside
// their namespace (check_isa_symbols.cmake): an inline function compiled there out of
// line would otherwise be shared with baseline code. Private to instruments/volume.

#if defined(FOVEA_VOLUME_X86_64_V3)
#define FOVEA_VOLUME_ISA x86_64_v3
#else
#define FOVEA_VOLUME_ISA baseline
#endif
