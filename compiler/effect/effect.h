// The D3DX9 effect binary (fx_2_0, what D3DXCreateEffect loads; docs/effects.md is the layout and its sources).
//
//   WriteEffect   .fx source -> the binary: parameters (types, defaults, annotations), samplers with their
//                 states, techniques, passes, states and the compiled shaders. What hlslc cannot encode is a
//                 located X9001 error and no binary.
//   ReadEffect    the binary -> Binary, every offset and count checked against the data (bad input is an error
//                 string, never a crash)
//   Listing       a readable listing of a Binary, the shaders disassembled
// No exceptions, no global state.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "compiler/reflect/reflect.h"
#include "compiler/support/diag.h"

namespace hlslc::effect {

inline constexpr uint32_t kEffectTag = 0xFEFF0901u;  // d3dx9_effect_version(9, 1)

// D3DXPARAMETER_TYPE and D3DXPARAMETER_CLASS numbers.
enum : uint32_t {
  kTypeVoid = 0, kTypeBool = 1, kTypeInt = 2, kTypeFloat = 3, kTypeString = 4, kTypeTexture = 5,
  kTypeTexture1D = 6, kTypeTexture2D = 7, kTypeTexture3D = 8, kTypeTextureCube = 9, kTypeSampler = 10,
  kTypeSampler1D = 11, kTypeSampler2D = 12, kTypeSampler3D = 13, kTypeSamplerCube = 14, kTypePixelShader = 15,
  kTypeVertexShader = 16,
};
enum : uint32_t {
  kClassScalar = 0, kClassVector = 1, kClassMatrixRows = 2, kClassMatrixColumns = 3, kClassObject = 4,
  kClassStruct = 5,
};

// A type description (the typedef record): for a parameter or annotation it carries the name and semantic.
struct TypeDesc {
  uint32_t type = kTypeVoid, cls = kClassScalar;
  std::string name, semantic;
  uint32_t elements = 0;  // 0: not an array
  uint32_t rows = 0, columns = 0;  // numeric classes
  std::vector<TypeDesc> members;   // struct
};

struct State;

// A decoded value: numeric dwords (float bits, int32, bool 0/1), object ids, or a sampler's states.
struct Value {
  std::vector<uint32_t> dwords;
  std::vector<uint32_t> objects;
  std::vector<State> samplerStates;
};

struct State {
  uint32_t operation = 0, index = 0;
  TypeDesc type;
  Value value;
};

struct Annotation {
  TypeDesc type;
  Value value;
};

struct Parameter {
  TypeDesc type;
  Value value;
  uint32_t flags = 0;  // 1 = shared
  std::vector<Annotation> annotations;
};

struct Pass {
  std::string name;
  std::vector<Annotation> annotations;
  std::vector<State> states;
};

struct Technique {
  std::string name;
  std::vector<Annotation> annotations;
  std::vector<Pass> passes;
};

struct ObjectData {  // object_data record: a string's bytes (with its NUL), a texture (empty)
  uint32_t id = 0;
  std::string bytes;
};

struct Resource {  // resource record: a shader or a parameter name for a state
  uint32_t technique = 0, index = 0, element = 0, state = 0, usage = 0;
  std::string bytes;
};

inline constexpr uint32_t kNoTechnique = 0xFFFFFFFFu;  // Resource::technique: a sampler parameter's state

struct Binary {
  uint32_t unstructuredSize = 0;
  uint32_t shaderCount = 0;  // the third count (Wine skips it)
  uint32_t objectCount = 0;
  std::vector<Parameter> parameters;
  std::vector<Technique> techniques;
  std::vector<ObjectData> objectData;
  std::vector<Resource> resources;
};

// True when the bytes start with the effect tag.
bool IsEffectBinary(std::span<const uint8_t> bytes);

// Parses an effect binary. nullopt with `error` ("offset 0x24: ...") when it is malformed.
std::optional<Binary> ReadEffect(std::span<const uint8_t> bytes, std::string& error);

// The listing `hlslc disasm` prints.
std::string Listing(const Binary& b);

// The object or resource bytes that belong to object `id` of a state (resources are found through the state that
// names them): nullptr when there are none.
const std::string* StateData(const Binary& b, uint32_t technique, uint32_t pass, uint32_t state);

// Compiles `source` as an effect (reflect::FromSource with /T fx_2_0) and encodes it. Errors (X9001 for what
// cannot be encoded) go to `diags`, located in the source; nullopt then. The compilation's own warnings are not
// reported again (the caller compiled it already).
std::optional<std::string> WriteEffect(const std::string& source, const driver::CompileOptions& options,
                                       SourceManager& sm, DiagEngine& diags);

}  // namespace hlslc::effect
