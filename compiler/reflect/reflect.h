// Reflection: what an effect, a shader or a piece of bytecode declares, as data and as JSON
// (docs/reflection.md is the schema, "hlslc-reflect/1").
//
//   FromSource    preprocesses and parses the source for the parameters (types, struct members, defaults,
//                 semantics, annotations), samplers and techniques, and compiles it (the effect, or /E /T) for
//                 each shader's constant table, inputs and outputs
//   FromBytecode  the constant table (CTAB) and the dcl/written registers of Direct3D 9 bytecode
//   ToJson        the JSON form
// No exceptions, no global state; bad input is a diagnostic (FromSource) or an error string (FromBytecode).
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "compiler/driver/driver.h"
#include "compiler/support/diag.h"
#include "vm/isa/ctab.h"

namespace hlslc::reflect {

inline constexpr const char* kSchema = "hlslc-reflect/1";

// An annotation value or a default value, typed: the playground builds UI controls from these.
struct Value {
  enum class Kind : uint8_t { String, Number, Bool, Vector, Expression } kind = Kind::Number;
  std::string text;             // String: the string; Expression: the expression as text
  double number = 0;            // Number
  bool boolean = false;         // Bool
  std::vector<double> vector;   // Vector: the components, flattened row by row
};

struct Member;

// D3DX type description. cls: "scalar", "vector", "matrix_rows", "matrix_columns", "object", "struct" (D3DXPC_*);
// type: "void", "bool", "int", "float", "string", "texture", "texture1d", "texture2d", "texture3d",
// "texturecube", "sampler", "sampler1d", "sampler2d", "sampler3d", "samplercube", "pixelshader",
// "vertexshader" (D3DXPT_*). elements: 0 for a non-array (as D3DX's Elements 1), else the array length.
struct Type {
  std::string cls = "vector", type = "float";
  std::string name;  // as declared: "float4x4", "LightInfo" (empty from bytecode)
  int rows = 1, columns = 1, elements = 0;
  std::vector<Member> members;
};

struct Member {
  std::string name;
  Type type;
  std::string semantic;
};

struct Annotation {
  std::string name;
  std::string type;  // as declared: string, float, float3, bool, int
  Value value;
};

struct RegisterRange {
  std::string set;  // "bool", "int4", "float4", "sampler" (D3DXRS_*)
  int index = 0, count = 0;
  std::string Name() const;  // "c4", "s0", "b1", "i0"
};

// One entry of a shader's constant table.
struct Constant {
  std::string name;
  RegisterRange reg;
  Type type;
  std::optional<std::vector<double>> defaultValue;  // from the table's DefaultValue (hlslc does not write it)
};

// A shader input or output: its semantic, the register it lives in, and the components declared/used.
struct SignatureElement {
  std::string semantic;  // POSITION, TEXCOORD, COLOR, NORMAL, ... (D3DDECLUSAGE names; VPOS, VFACE)
  int index = 0;
  std::string reg;       // v0, t1, oPos, oT0, o3, oC0, r0 (ps_1_x colour)
  std::string mask;      // "xyzw", "xy", ...
};

struct Shader {
  std::string stage;       // "vertex", "pixel"
  std::string profile;     // the version of the bytecode: vs_1_1, ps_2_0, ...
  std::string entry;       // empty from bytecode
  std::vector<std::string> arguments;  // compile vs_2_0 VS(true, 2): the arguments as written
  std::string creator, target;         // from the constant table
  bool hasConstantTable = false;
  std::vector<Constant> constants;
  std::vector<SignatureElement> inputs, outputs;
  int instructionSlots = 0;
  std::vector<uint32_t> tokens;  // the bytecode (not in the JSON)
};

struct State {
  std::string name;
  int index = -1;     // Texture[1] = ...: 1; -1 when not indexed
  std::string value;  // as written (normalised spacing): "true", "SrcAlpha", "<DiffuseMap>", "compile vs_1_1 VS()"
  int shader = -1;    // VertexShader/PixelShader = compile ...: index into Pass::shaders
};

struct Pass {
  std::string name;
  std::vector<Annotation> annotations;
  std::vector<State> states;
  std::vector<Shader> shaders;
};

struct Technique {
  std::string name;
  std::vector<Annotation> annotations;
  std::vector<Pass> passes;
};

struct Parameter {
  std::string name;
  Type type;
  std::string semantic;
  std::vector<std::string> modifiers;       // "static", "shared", "const", "uniform", "row_major", ...
  std::vector<Annotation> annotations;
  std::optional<Value> defaultValue;        // numbers from literals, initializer lists and constructors
  std::optional<RegisterRange> reg;         // register(c4) as written, else the binding every shader agrees on
};

struct Sampler {
  std::string name;
  std::string type;     // "sampler2d", ...
  std::string texture;  // Texture = <DiffuseMap>: "DiffuseMap"
  std::vector<State> states;
};

struct Reflection {
  std::string kind;  // "effect", "shader" (/E /T), "source" (parameters only), "bytecode"
  std::string file;
  std::vector<Parameter> parameters;
  std::vector<Sampler> samplers;
  std::vector<Technique> techniques;
  std::vector<Shader> shaders;  // "shader" and "bytecode": the one shader
  std::vector<std::string> notes;
};

struct Options {
  driver::CompileOptions compile;  // file, includeDirs, defines, readFile, rowMajor, ...; target/entry below
  // Empty: the effect (fx_2_0) when the source has techniques, else the parameters only. Otherwise a shader
  // profile, compiled at `entry`.
  std::string target;
  std::string entry = "main";
};

// Reflects HLSL or .fx source. Compile errors are diagnostics in `diags` (whose SourceManager is `sm`); nullopt
// then.
// A string literal token's text (with or without its quotes) with \" \\ \n \t unescaped: annotation and
// state strings, as reflection and the effect writer read them.
std::string StringValue(const std::string& token);

std::optional<Reflection> FromSource(const std::string& source, const Options& options, SourceManager& sm,
                                     DiagEngine& diags);

// Reflects Direct3D 9 bytecode. nullopt with `error` ("token 12: ...", "malformed constant table: ...") when it
// does not decode. Bytecode without a constant table is reflected without constants, with a note.
std::optional<Reflection> FromBytecode(std::span<const uint32_t> tokens, std::string& error);

// True when the bytes look like Direct3D 9 bytecode: a whole number of tokens and a vs/ps version token first.
bool IsBytecode(const std::string& bytes);

// The shader-level part (constant table, inputs, outputs, slots) of a decoded program.
Shader DescribeProgram(const isa::Program& program, const std::optional<isa::ConstantTable>& table);

nlohmann::ordered_json ToJson(const Reflection& r);
nlohmann::ordered_json ToJson(const Value& v);
nlohmann::ordered_json ToJson(const Type& t);

// The D3DX names: "matrix_columns" for D3DXPC_MATRIX_COLUMNS (3), "sampler2d" for D3DXPT_SAMPLER2D (12), ...
std::string ClassName(int d3dxClass);
std::string TypeName(int d3dxType);
std::string RegisterSetName(int d3dxRegisterSet);

}  // namespace hlslc::reflect
