// The hlslc subcommands other than compiling: each takes the arguments after its name and returns the exit code.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace hlslc::tool {

int Disasm(const std::vector<std::string>& args);  // cmd_asm.cpp
int Asm(const std::vector<std::string>& args);     // cmd_asm.cpp
int Fit(const std::vector<std::string>& args);     // cmd_fit.cpp
int Render(const std::vector<std::string>& args);  // cmd_render.cpp
int Serve(const std::vector<std::string>& args);   // cmd_serve.cpp
int Trade(const std::vector<std::string>& args);   // cmd_trade.cpp
int Reflect(const std::vector<std::string>& args);  // cmd_reflect.cpp
int Batch(const std::vector<std::string>& args);   // cmd_batch.cpp

std::string Bytes(const std::vector<uint32_t>& tokens);  // tokens as little-endian bytes

}  // namespace hlslc::tool
