#pragma once
#include <map>
#include <string>

#include "compiler/driver/driver.h"

namespace test {

struct Compiled {
  hlslc::driver::CompileResult result;
  std::string diags;
};

// Compiles in memory; `files` serves #include.
inline Compiled CompileText(const std::string& src, const std::string& target, const std::string& entry,
                            std::map<std::string, std::string> files = {}) {
  hlslc::SourceManager sm;
  hlslc::DiagEngine diags(sm);
  hlslc::driver::CompileOptions o;
  o.file = "t.hlsl";
  o.target = target;
  o.entry = entry;
  o.readFile = [files](const std::string& p) -> std::optional<std::string> {
    auto it = files.find(p);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  Compiled c;
  c.result = hlslc::driver::Compile(src, o, sm, diags);
  c.diags = diags.FormatAll(hlslc::DiagFormat::Fxc, false);
  return c;
}

}  // namespace test
