// The fx_2_0 state table: every state an effect pass or sampler_state can set, by the operation number the
// effect binary stores (the index into d3dx9's table), with the kind of value it takes and, for enumerations,
// the value names. Data only (states.cpp); docs/effects.md names the sources.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hlslc::effect {

// What a state's value is in the binary.
enum class StateKind : uint8_t {
  Bool,      // BOOL scalar (0/1)
  Int,       // INT scalar: a DWORD, an enumeration value or flags
  Float,     // FLOAT scalar
  Vector4,   // FLOAT vector 4 (material and light colours)
  Vector3,   // FLOAT vector 3 (light position and direction)
  Matrix,    // FLOAT 4x4 (transforms)
  Shader,    // VERTEXSHADER / PIXELSHADER object
  Texture,   // TEXTURE object (a reference to a texture parameter)
  ConstFloat,   // VertexShaderConstantF / PixelShaderConstantF (and the unsuffixed name): FLOAT, 1 to 4 per register
  ConstBool,    // ...ConstantB: BOOL, one per register
  ConstInt,     // ...ConstantI: INT, 4 per register
  ConstRows,    // ...Constant1 to 4: FLOAT 1 to 4 registers of 4 (float4, float4x2, float4x3, float4x4)
  Sampler,      // Sampler[n] = <s>: a reference to a sampler parameter
};

// The value names of an enumerated state (D3DBLEND, D3DCMPFUNC, ...); None for plain numbers.
enum class StateEnum : uint8_t {
  None, ZBuffer, Fill, Shade, Blend, Cull, Cmp, StencilOp, BlendOp, Fog, MaterialSource, VertexBlend, PatchEdge,
  Degree, ColorWrite, Wrap, TextureOp, TextureArg, TextureTransform, LightType, Address, Filter,
};

struct StateInfo {
  const char* name;  // as written in .fx (matched without regard to case)
  StateKind kind;
  StateEnum values;
  uint16_t maxIndex;  // largest index (LightEnable[7], Texture[260]); 0 = not indexed
};

inline constexpr uint32_t kStateCount = 179;      // operations 0 ... 178
inline constexpr uint32_t kFirstSamplerState = 164;  // Texture; sampler_state { } uses 164 ... 177

// The state with operation `op`, or null past the table.
const StateInfo* StateByOp(uint32_t op);
// The operation of a state name as written in a pass (sampler states included: MinFilter[0] = ...), or nullopt.
std::optional<uint32_t> StateOpByName(std::string_view name);
// The index a state name implies when none is written (World1: 1), else 0.
uint32_t StateDefaultIndex(std::string_view name);
// An enumeration value name (case-insensitive, with or without the D3D prefix) to its number.
std::optional<uint32_t> EnumValue(StateEnum e, std::string_view name);
// The name of a value of an enumerated state, or "" when no name has that number.
std::string EnumName(StateEnum e, uint32_t value);

}  // namespace hlslc::effect
