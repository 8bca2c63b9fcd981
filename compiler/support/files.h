// Reading files, and writing them without ever leaving a truncated output behind (temporary file + rename).
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hlslc {

std::optional<std::string> ReadFile(const std::string& path);
bool WriteFileAtomic(const std::string& path, const std::string& data);
// The same, with `error` naming the path and the reason ("cannot write 'x': Is a directory").
bool WriteFileAtomic(const std::string& path, const std::string& data, std::string& error);
// All files or none: each is written to a temporary next to it, and only when every one is complete are they
// renamed into place. On failure no output is created or changed, and `error` names the path and the reason.
bool WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files, std::string& error);
// Moves a finished temporary file into place (removing it when that fails).
bool CommitFile(const std::string& tmp, const std::string& path);

}  // namespace hlslc
