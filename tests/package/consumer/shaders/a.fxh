#include "sub/b.fxh"
float4 Scale(float4 v) { return v * SCALE_FACTOR; }
