#include "compiler/support/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace hlslc {

std::optional<std::string> ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool CommitFile(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) std::filesystem::remove(tmp, ec);
  return !ec;
}

bool WriteFileAtomic(const std::string& path, const std::string& data) {
  std::string error;
  return WriteFileAtomic(path, data, error);
}

bool WriteFileAtomic(const std::string& path, const std::string& data, std::string& error) {
  return WriteFilesAtomic({{path, data}}, error);
}

namespace {

bool WriteTemporary(const std::string& path, const std::string& tmp, const std::string& data, std::string& error) {
  std::error_code ec;
  if (path.empty()) {
    error = "cannot write an output file with an empty name";
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    error = "cannot write '" + path + "': it is a directory";
    return false;
  }
  errno = 0;
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = "cannot write '" + path + "': " + (errno ? std::strerror(errno) : "cannot create the file");
    return false;
  }
  out.write(data.data(), std::streamsize(data.size()));
  out.close();
  if (!out) {
    error = "cannot write '" + path + "': " + (errno ? std::strerror(errno) : "write failed");
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace

bool WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files, std::string& error) {
  std::vector<std::string> temps;
  auto discard = [&] {
    std::error_code ec;
    for (const std::string& t : temps) std::filesystem::remove(t, ec);
  };
  for (const auto& [path, data] : files) {
    // Unique to the process and thread, so that concurrent writers of one path (two jobs of a batch, two
    // hlslc processes in a parallel build) never share a temporary: the last rename wins, and no file is torn.
    std::string tmp = path + ".hlslc-tmp-" + std::to_string(getpid()) + "-" +
                      std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
    if (!WriteTemporary(path, tmp, data, error)) {
      discard();
      return false;
    }
    temps.push_back(tmp);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(temps[i], files[i].first, ec);
    if (ec) {
      error = "cannot write '" + files[i].first + "': " + ec.message();
      for (size_t k = i; k < temps.size(); ++k) std::filesystem::remove(temps[k], ec);
      return false;
    }
  }
  return true;
}

}  // namespace hlslc
