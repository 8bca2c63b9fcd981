// Reading files, and writing them without ever leaving a truncated output behind (temporary file + rename).
#pragma once
#include <optional>
#include <string>

namespace hlslc {

std::optional<std::string> ReadFile(const std::string& path);
bool WriteFileAtomic(const std::string& path, const std::string& data);
// Moves a finished temporary file into place (removing it when that fails).
bool CommitFile(const std::string& tmp, const std::string& path);

}  // namespace hlslc
