// The fx_2_0 state table as data. Operation numbers: the order of Wine's dlls/d3dx9_36/effect.c `state_table`,
// which vkd3d's libs/vkd3d-shader/fx.c `fx_2_pass_states`/`fx_2_sampler_states` agree with (anchors 0 ZEnable,
// 16 FogColor, 64 PointScaleEnable, 80 AntialiasedLineEnable, 96 BlendFactor, 103 ColorOp, 146 VertexShader,
// 164 Texture, 176 ElementIndex). Value numbers: the D3D9 enumerations of Wine's include/d3d9types.h.
#include "compiler/effect/states.h"

#include <cctype>
#include <utility>

namespace hlslc::effect {

namespace {

using K = StateKind;
using E = StateEnum;

constexpr StateInfo kStates[kStateCount] = {
    {"ZEnable", K::Int, E::ZBuffer, 0},                 // 0
    {"FillMode", K::Int, E::Fill, 0},
    {"ShadeMode", K::Int, E::Shade, 0},
    {"ZWriteEnable", K::Bool, E::None, 0},
    {"AlphaTestEnable", K::Bool, E::None, 0},
    {"LastPixel", K::Bool, E::None, 0},
    {"SrcBlend", K::Int, E::Blend, 0},
    {"DestBlend", K::Int, E::Blend, 0},
    {"CullMode", K::Int, E::Cull, 0},                   // 8
    {"ZFunc", K::Int, E::Cmp, 0},
    {"AlphaRef", K::Int, E::None, 0},
    {"AlphaFunc", K::Int, E::Cmp, 0},
    {"DitherEnable", K::Bool, E::None, 0},
    {"AlphaBlendEnable", K::Bool, E::None, 0},
    {"FogEnable", K::Bool, E::None, 0},
    {"SpecularEnable", K::Bool, E::None, 0},
    {"FogColor", K::Int, E::None, 0},                   // 16
    {"FogTableMode", K::Int, E::Fog, 0},
    {"FogStart", K::Float, E::None, 0},
    {"FogEnd", K::Float, E::None, 0},
    {"FogDensity", K::Float, E::None, 0},
    {"RangeFogEnable", K::Bool, E::None, 0},
    {"StencilEnable", K::Bool, E::None, 0},
    {"StencilFail", K::Int, E::StencilOp, 0},
    {"StencilZFail", K::Int, E::StencilOp, 0},
    {"StencilPass", K::Int, E::StencilOp, 0},
    {"StencilFunc", K::Int, E::Cmp, 0},
    {"StencilRef", K::Int, E::None, 0},
    {"StencilMask", K::Int, E::None, 0},
    {"StencilWriteMask", K::Int, E::None, 0},
    {"TextureFactor", K::Int, E::None, 0},              // 30
    {"Wrap0", K::Int, E::Wrap, 0},
    {"Wrap1", K::Int, E::Wrap, 0},
    {"Wrap2", K::Int, E::Wrap, 0},
    {"Wrap3", K::Int, E::Wrap, 0},
    {"Wrap4", K::Int, E::Wrap, 0},
    {"Wrap5", K::Int, E::Wrap, 0},
    {"Wrap6", K::Int, E::Wrap, 0},
    {"Wrap7", K::Int, E::Wrap, 0},
    {"Wrap8", K::Int, E::Wrap, 0},
    {"Wrap9", K::Int, E::Wrap, 0},
    {"Wrap10", K::Int, E::Wrap, 0},
    {"Wrap11", K::Int, E::Wrap, 0},
    {"Wrap12", K::Int, E::Wrap, 0},
    {"Wrap13", K::Int, E::Wrap, 0},
    {"Wrap14", K::Int, E::Wrap, 0},
    {"Wrap15", K::Int, E::Wrap, 0},                     // 46
    {"Clipping", K::Bool, E::None, 0},
    {"Lighting", K::Bool, E::None, 0},
    {"Ambient", K::Int, E::None, 0},
    {"FogVertexMode", K::Int, E::Fog, 0},
    {"ColorVertex", K::Bool, E::None, 0},
    {"LocalViewer", K::Bool, E::None, 0},
    {"NormalizeNormals", K::Bool, E::None, 0},
    {"DiffuseMaterialSource", K::Int, E::MaterialSource, 0},
    {"SpecularMaterialSource", K::Int, E::MaterialSource, 0},
    {"AmbientMaterialSource", K::Int, E::MaterialSource, 0},
    {"EmissiveMaterialSource", K::Int, E::MaterialSource, 0},
    {"VertexBlend", K::Int, E::VertexBlend, 0},         // 58
    {"ClipPlaneEnable", K::Int, E::None, 0},
    {"PointSize", K::Float, E::None, 0},
    {"PointSize_Min", K::Float, E::None, 0},
    {"PointSize_Max", K::Float, E::None, 0},
    {"PointSpriteEnable", K::Bool, E::None, 0},
    {"PointScaleEnable", K::Bool, E::None, 0},          // 64
    {"PointScale_A", K::Float, E::None, 0},
    {"PointScale_B", K::Float, E::None, 0},
    {"PointScale_C", K::Float, E::None, 0},
    {"MultiSampleAntialias", K::Bool, E::None, 0},      // 68
    {"MultiSampleMask", K::Int, E::None, 0},
    {"PatchEdgeStyle", K::Int, E::PatchEdge, 0},
    {"DebugMonitorToken", K::Int, E::None, 0},
    {"IndexedVertexBlendEnable", K::Bool, E::None, 0},
    {"ColorWriteEnable", K::Int, E::ColorWrite, 0},
    {"TweenFactor", K::Float, E::None, 0},
    {"BlendOp", K::Int, E::BlendOp, 0},
    {"PositionDegree", K::Int, E::Degree, 0},           // 76
    {"NormalDegree", K::Int, E::Degree, 0},
    {"ScissorTestEnable", K::Bool, E::None, 0},
    {"SlopeScaleDepthBias", K::Float, E::None, 0},
    {"AntialiasedLineEnable", K::Bool, E::None, 0},     // 80
    {"MinTessellationLevel", K::Float, E::None, 0},
    {"MaxTessellationLevel", K::Float, E::None, 0},
    {"AdaptiveTess_X", K::Float, E::None, 0},
    {"AdaptiveTess_Y", K::Float, E::None, 0},
    {"AdaptiveTess_Z", K::Float, E::None, 0},
    {"AdaptiveTess_W", K::Float, E::None, 0},
    {"EnableAdaptiveTessellation", K::Bool, E::None, 0},  // 87
    {"TwoSidedStencilMode", K::Bool, E::None, 0},
    {"CCW_StencilFail", K::Int, E::StencilOp, 0},
    {"CCW_StencilZFail", K::Int, E::StencilOp, 0},
    {"CCW_StencilPass", K::Int, E::StencilOp, 0},
    {"CCW_StencilFunc", K::Int, E::Cmp, 0},
    {"ColorWriteEnable1", K::Int, E::ColorWrite, 0},    // 93
    {"ColorWriteEnable2", K::Int, E::ColorWrite, 0},
    {"ColorWriteEnable3", K::Int, E::ColorWrite, 0},
    {"BlendFactor", K::Int, E::None, 0},                // 96
    {"SRGBWriteEnable", K::Bool, E::None, 0},
    {"DepthBias", K::Float, E::None, 0},
    {"SeparateAlphaBlendEnable", K::Bool, E::None, 0},
    {"SrcBlendAlpha", K::Int, E::Blend, 0},
    {"DestBlendAlpha", K::Int, E::Blend, 0},
    {"BlendOpAlpha", K::Int, E::BlendOp, 0},            // 102
    // Texture stage states, index = stage 0-7.
    {"ColorOp", K::Int, E::TextureOp, 7},               // 103
    {"ColorArg0", K::Int, E::TextureArg, 7},
    {"ColorArg1", K::Int, E::TextureArg, 7},
    {"ColorArg2", K::Int, E::TextureArg, 7},
    {"AlphaOp", K::Int, E::TextureOp, 7},
    {"AlphaArg0", K::Int, E::TextureArg, 7},
    {"AlphaArg1", K::Int, E::TextureArg, 7},
    {"AlphaArg2", K::Int, E::TextureArg, 7},
    {"ResultArg", K::Int, E::TextureArg, 7},
    {"BumpEnvMat00", K::Float, E::None, 7},
    {"BumpEnvMat01", K::Float, E::None, 7},
    {"BumpEnvMat10", K::Float, E::None, 7},
    {"BumpEnvMat11", K::Float, E::None, 7},
    {"TexCoordIndex", K::Int, E::None, 7},              // 116
    {"BumpEnvLScale", K::Float, E::None, 7},
    {"BumpEnvLOffset", K::Float, E::None, 7},
    {"TextureTransformFlags", K::Int, E::TextureTransform, 7},
    {"Constant", K::Int, E::None, 7},                   // 120
    {"NPatchMode", K::Float, E::None, 0},
    {"FVF", K::Int, E::None, 0},
    {"ProjectionTransform", K::Matrix, E::None, 0},
    {"ViewTransform", K::Matrix, E::None, 0},
    {"WorldTransform", K::Matrix, E::None, 255},        // 125
    {"TextureTransform", K::Matrix, E::None, 7},
    {"MaterialDiffuse", K::Vector4, E::None, 0},
    {"MaterialAmbient", K::Vector4, E::None, 0},
    {"MaterialSpecular", K::Vector4, E::None, 0},
    {"MaterialEmissive", K::Vector4, E::None, 0},
    {"MaterialPower", K::Float, E::None, 0},
    // Light states, index = light.
    {"LightType", K::Int, E::LightType, 65535},         // 132
    {"LightDiffuse", K::Vector4, E::None, 65535},
    {"LightSpecular", K::Vector4, E::None, 65535},
    {"LightAmbient", K::Vector4, E::None, 65535},
    {"LightPosition", K::Vector3, E::None, 65535},
    {"LightDirection", K::Vector3, E::None, 65535},
    {"LightRange", K::Float, E::None, 65535},
    {"LightFalloff", K::Float, E::None, 65535},
    {"LightAttenuation0", K::Float, E::None, 65535},
    {"LightAttenuation1", K::Float, E::None, 65535},
    {"LightAttenuation2", K::Float, E::None, 65535},
    {"LightTheta", K::Float, E::None, 65535},           // 143
    {"LightPhi", K::Float, E::None, 65535},
    {"LightEnable", K::Bool, E::None, 65535},           // 145
    {"VertexShader", K::Shader, E::None, 0},            // 146
    {"PixelShader", K::Shader, E::None, 0},             // 147
    {"VertexShaderConstantF", K::ConstFloat, E::None, 65535},
    {"VertexShaderConstantB", K::ConstBool, E::None, 65535},
    {"VertexShaderConstantI", K::ConstInt, E::None, 65535},
    {"VertexShaderConstant", K::ConstFloat, E::None, 65535},
    {"VertexShaderConstant1", K::ConstRows, E::None, 65535},
    {"VertexShaderConstant2", K::ConstRows, E::None, 65535},
    {"VertexShaderConstant3", K::ConstRows, E::None, 65535},
    {"VertexShaderConstant4", K::ConstRows, E::None, 65535},
    {"PixelShaderConstantF", K::ConstFloat, E::None, 65535},  // 156
    {"PixelShaderConstantB", K::ConstBool, E::None, 65535},
    {"PixelShaderConstantI", K::ConstInt, E::None, 65535},
    {"PixelShaderConstant", K::ConstFloat, E::None, 65535},
    {"PixelShaderConstant1", K::ConstRows, E::None, 65535},
    {"PixelShaderConstant2", K::ConstRows, E::None, 65535},
    {"PixelShaderConstant3", K::ConstRows, E::None, 65535},
    {"PixelShaderConstant4", K::ConstRows, E::None, 65535},
    // Sampler states: index = sampler 0-260 in a pass, 0 in sampler_state { }.
    {"Texture", K::Texture, E::None, 260},              // 164
    {"AddressU", K::Int, E::Address, 260},
    {"AddressV", K::Int, E::Address, 260},
    {"AddressW", K::Int, E::Address, 260},
    {"BorderColor", K::Int, E::None, 260},
    {"MagFilter", K::Int, E::Filter, 260},
    {"MinFilter", K::Int, E::Filter, 260},
    {"MipFilter", K::Int, E::Filter, 260},
    {"MipMapLodBias", K::Float, E::None, 260},
    {"MaxMipLevel", K::Int, E::None, 260},
    {"MaxAnisotropy", K::Int, E::None, 260},
    {"SRGBTexture", K::Bool, E::None, 260},
    {"ElementIndex", K::Int, E::None, 260},             // 176
    {"DMAPOffset", K::Int, E::None, 260},
    {"Sampler", K::Sampler, E::None, 260},              // 178
};

// Names fxc also accepts for a state (the D3DTS_ transform names without "Transform").
// World1 is D3DTS_WORLD1, the world matrix at index 1 (D3DTS_WORLDMATRIX(1)).
struct Alias {
  const char* name;
  uint32_t op, index;
};
constexpr Alias kAliases[] = {
    {"Projection", 123, 0}, {"View", 124, 0}, {"World", 125, 0}, {"World1", 125, 1}, {"PointSizeMin", 61, 0},
    {"PointSizeMax", 62, 0},
};

struct EnumEntry {
  StateEnum e;
  const char* name;
  uint32_t value;
};

// D3D9 enumerations (include/d3d9types.h): D3DZBUFFERTYPE, D3DFILLMODE, D3DSHADEMODE, D3DBLEND, D3DCULL,
// D3DCMPFUNC, D3DSTENCILOP, D3DBLENDOP, D3DFOGMODE, D3DMATERIALCOLORSOURCE, D3DVERTEXBLENDFLAGS,
// D3DPATCHEDGESTYLE, D3DDEGREETYPE, D3DCOLORWRITEENABLE_*, D3DWRAP_*, D3DTEXTUREOP, D3DTA_*,
// D3DTEXTURETRANSFORMFLAGS, D3DLIGHTTYPE, D3DTEXTUREADDRESS, D3DTEXTUREFILTERTYPE.
constexpr EnumEntry kEnums[] = {
    {E::ZBuffer, "FALSE", 0}, {E::ZBuffer, "TRUE", 1}, {E::ZBuffer, "USEW", 2},
    {E::Fill, "POINT", 1}, {E::Fill, "WIREFRAME", 2}, {E::Fill, "SOLID", 3},
    {E::Shade, "FLAT", 1}, {E::Shade, "GOURAUD", 2}, {E::Shade, "PHONG", 3},
    {E::Blend, "ZERO", 1}, {E::Blend, "ONE", 2}, {E::Blend, "SRCCOLOR", 3}, {E::Blend, "INVSRCCOLOR", 4},
    {E::Blend, "SRCALPHA", 5}, {E::Blend, "INVSRCALPHA", 6}, {E::Blend, "DESTALPHA", 7},
    {E::Blend, "INVDESTALPHA", 8}, {E::Blend, "DESTCOLOR", 9}, {E::Blend, "INVDESTCOLOR", 10},
    {E::Blend, "SRCALPHASAT", 11}, {E::Blend, "BOTHSRCALPHA", 12}, {E::Blend, "BOTHINVSRCALPHA", 13},
    {E::Blend, "BLENDFACTOR", 14}, {E::Blend, "INVBLENDFACTOR", 15}, {E::Blend, "SRCCOLOR2", 16},
    {E::Blend, "INVSRCCOLOR2", 17},
    {E::Cull, "NONE", 1}, {E::Cull, "CW", 2}, {E::Cull, "CCW", 3},
    {E::Cmp, "NEVER", 1}, {E::Cmp, "LESS", 2}, {E::Cmp, "EQUAL", 3}, {E::Cmp, "LESSEQUAL", 4},
    {E::Cmp, "GREATER", 5}, {E::Cmp, "NOTEQUAL", 6}, {E::Cmp, "GREATEREQUAL", 7}, {E::Cmp, "ALWAYS", 8},
    {E::StencilOp, "KEEP", 1}, {E::StencilOp, "ZERO", 2}, {E::StencilOp, "REPLACE", 3},
    {E::StencilOp, "INCRSAT", 4}, {E::StencilOp, "DECRSAT", 5}, {E::StencilOp, "INVERT", 6},
    {E::StencilOp, "INCR", 7}, {E::StencilOp, "DECR", 8},
    {E::BlendOp, "ADD", 1}, {E::BlendOp, "SUBTRACT", 2}, {E::BlendOp, "REVSUBTRACT", 3}, {E::BlendOp, "MIN", 4},
    {E::BlendOp, "MAX", 5},
    {E::Fog, "NONE", 0}, {E::Fog, "EXP", 1}, {E::Fog, "EXP2", 2}, {E::Fog, "LINEAR", 3},
    {E::MaterialSource, "MATERIAL", 0}, {E::MaterialSource, "COLOR1", 1}, {E::MaterialSource, "COLOR2", 2},
    {E::VertexBlend, "DISABLE", 0}, {E::VertexBlend, "1WEIGHTS", 1}, {E::VertexBlend, "2WEIGHTS", 2},
    {E::VertexBlend, "3WEIGHTS", 3}, {E::VertexBlend, "TWEENING", 255}, {E::VertexBlend, "0WEIGHTS", 256},
    {E::PatchEdge, "DISCRETE", 0}, {E::PatchEdge, "CONTINUOUS", 1},
    {E::Degree, "LINEAR", 1}, {E::Degree, "QUADRATIC", 2}, {E::Degree, "CUBIC", 3}, {E::Degree, "QUINTIC", 5},
    {E::ColorWrite, "RED", 1}, {E::ColorWrite, "GREEN", 2}, {E::ColorWrite, "BLUE", 4}, {E::ColorWrite, "ALPHA", 8},
    {E::Wrap, "U", 1}, {E::Wrap, "V", 2}, {E::Wrap, "W", 4}, {E::Wrap, "COORD0", 1}, {E::Wrap, "COORD1", 2},
    {E::Wrap, "COORD2", 4}, {E::Wrap, "COORD3", 8},
    {E::TextureOp, "DISABLE", 1}, {E::TextureOp, "SELECTARG1", 2}, {E::TextureOp, "SELECTARG2", 3},
    {E::TextureOp, "MODULATE", 4}, {E::TextureOp, "MODULATE2X", 5}, {E::TextureOp, "MODULATE4X", 6},
    {E::TextureOp, "ADD", 7}, {E::TextureOp, "ADDSIGNED", 8}, {E::TextureOp, "ADDSIGNED2X", 9},
    {E::TextureOp, "SUBTRACT", 10}, {E::TextureOp, "ADDSMOOTH", 11}, {E::TextureOp, "BLENDDIFFUSEALPHA", 12},
    {E::TextureOp, "BLENDTEXTUREALPHA", 13}, {E::TextureOp, "BLENDFACTORALPHA", 14},
    {E::TextureOp, "BLENDTEXTUREALPHAPM", 15}, {E::TextureOp, "BLENDCURRENTALPHA", 16},
    {E::TextureOp, "PREMODULATE", 17}, {E::TextureOp, "MODULATEALPHA_ADDCOLOR", 18},
    {E::TextureOp, "MODULATECOLOR_ADDALPHA", 19}, {E::TextureOp, "MODULATEINVALPHA_ADDCOLOR", 20},
    {E::TextureOp, "MODULATEINVCOLOR_ADDALPHA", 21}, {E::TextureOp, "BUMPENVMAP", 22},
    {E::TextureOp, "BUMPENVMAPLUMINANCE", 23}, {E::TextureOp, "DOTPRODUCT3", 24},
    {E::TextureOp, "MULTIPLYADD", 25}, {E::TextureOp, "LERP", 26},
    {E::TextureArg, "DIFFUSE", 0}, {E::TextureArg, "CURRENT", 1}, {E::TextureArg, "TEXTURE", 2},
    {E::TextureArg, "TFACTOR", 3}, {E::TextureArg, "SPECULAR", 4}, {E::TextureArg, "TEMP", 5},
    {E::TextureArg, "CONSTANT", 6}, {E::TextureArg, "COMPLEMENT", 16}, {E::TextureArg, "ALPHAREPLICATE", 32},
    {E::TextureTransform, "DISABLE", 0}, {E::TextureTransform, "COUNT1", 1}, {E::TextureTransform, "COUNT2", 2},
    {E::TextureTransform, "COUNT3", 3}, {E::TextureTransform, "COUNT4", 4},
    {E::TextureTransform, "PROJECTED", 256},
    {E::LightType, "POINT", 1}, {E::LightType, "SPOT", 2}, {E::LightType, "DIRECTIONAL", 3},
    {E::Address, "WRAP", 1}, {E::Address, "MIRROR", 2}, {E::Address, "CLAMP", 3}, {E::Address, "BORDER", 4},
    {E::Address, "MIRRORONCE", 5},
    {E::Filter, "NONE", 0}, {E::Filter, "POINT", 1}, {E::Filter, "LINEAR", 2}, {E::Filter, "ANISOTROPIC", 3},
    {E::Filter, "PYRAMIDALQUAD", 6}, {E::Filter, "GAUSSIANQUAD", 7}, {E::Filter, "CONVOLUTIONMONO", 8},
};

// The D3D prefixes a value may be written with (D3DBLEND_SRCALPHA, BLEND_SRCALPHA, SRCALPHA).
constexpr const char* kPrefixes[] = {"D3DZB_", "D3DFILL_", "D3DSHADE_", "D3DBLEND_", "D3DCULL_", "D3DCMP_",
                                     "D3DSTENCILOP_", "D3DBLENDOP_", "D3DFOG_", "D3DMCS_", "D3DVBF_",
                                     "D3DPATCHEDGE_", "D3DDEGREE_", "D3DCOLORWRITEENABLE_", "D3DWRAP_",
                                     "D3DWRAPCOORD_", "D3DTOP_", "D3DTA_", "D3DTTFF_", "D3DLIGHT_", "D3DTADDRESS_",
                                     "D3DTEXF_"};

bool IEqual(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

bool IStarts(std::string_view s, std::string_view prefix) {
  return s.size() > prefix.size() && IEqual(s.substr(0, prefix.size()), prefix);
}

}  // namespace

const StateInfo* StateByOp(uint32_t op) { return op < kStateCount ? &kStates[op] : nullptr; }

std::optional<uint32_t> StateOpByName(std::string_view name) {
  for (uint32_t i = 0; i < kStateCount; ++i)
    if (IEqual(name, kStates[i].name)) return i;
  for (const Alias& a : kAliases)
    if (IEqual(name, a.name)) return a.op;
  return std::nullopt;
}

uint32_t StateDefaultIndex(std::string_view name) {
  for (const Alias& a : kAliases)
    if (IEqual(name, a.name)) return a.index;
  return 0;
}

std::optional<uint32_t> EnumValue(StateEnum e, std::string_view name) {
  if (e == StateEnum::None) return std::nullopt;
  for (const char* p : kPrefixes)
    if (IStarts(name, p)) {
      name.remove_prefix(std::string_view(p).size());
      break;
    }
  for (const EnumEntry& x : kEnums)
    if (x.e == e && IEqual(name, x.name)) return x.value;
  return std::nullopt;
}

std::string EnumName(StateEnum e, uint32_t value) {
  for (const EnumEntry& x : kEnums)
    if (x.e == e && x.value == value) return x.name;
  return "";
}

}  // namespace hlslc::effect
