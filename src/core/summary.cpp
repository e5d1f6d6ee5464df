#include "core/summary.hpp"

#include "core/error.hpp"
#include "core/output_files.hpp"

namespace octometric {

std::string Summary::pointer(const std::string& dotted) {
  std::string p = "/";
  for (char c : dotted) p += (c == '.') ? '/' : c;
  return p;
}

bool Summary::contains(const std::string& key) const {
  return json_.contains(nlohmann::json::json_pointer(pointer(key)));
}

const nlohmann::json& Summary::at(const std::string& key) const {
  if (!contains(key)) throw Error("summary has no key '" + key + "'");
  return json_.at(nlohmann::json::json_pointer(pointer(key)));
}

void Summary::write(const std::filesystem::path& path) const {
  write_file_atomically(path, [&](std::ostream& out) { out << json_.dump(2) << "\n"; });
}

}  // namespace octometric
