// semloc_json_same A.json B.json [KEY...]: exit 0 when the two JSON documents are equal apart
// from object members whose name is one of KEY or ends with "_seconds", "seconds" or "_ms"
// (times); else prints the first difference (its JSON pointer) and exits 1. Exit 2: unreadable.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace {

using nlohmann::json;

bool ignored(const std::string& key, const std::set<std::string>& keys) {
  auto ends = [&key](const std::string& s) {
    return key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  return keys.count(key) || ends("seconds") || ends("_ms");
}

// The first difference under `at`, empty when equal.
std::string difference(const json& a, const json& b, const std::string& at,
                       const std::set<std::string>& keys) {
  if (a.type() != b.type()) return at + ": " + a.dump() + " vs " + b.dump();
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (ignored(k, keys)) continue;
      if (!b.contains(k)) return at + "/" + k + ": missing in the second";
      if (auto d = difference(v, b[k], at + "/" + k, keys); !d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!ignored(k, keys) && !a.contains(k)) return at + "/" + k + ": missing in the first";
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size())
      return at + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " items";
    for (size_t i = 0; i < a.size(); ++i)
      if (auto d = difference(a[i], b[i], at + "/" + std::to_string(i), keys); !d.empty()) return d;
    return "";
  }
  return a == b ? "" : at + ": " + a.dump() + " vs " + b.dump();
}

bool load(const char* path, json* j) {
  std::ifstream in(path);
  if (!in) return false;
  *j = json::parse(in, nullptr, false);
  return !j->is_discarded();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: semloc_json_same A.json B.json [IGNORED_KEY...]\n";
    return 2;
  }
  json a, b;
  for (int i : {1, 2})
    if (!load(argv[i], i == 1 ? &a : &b)) {
      std::cerr << argv[i] << ": not readable as JSON\n";
      return 2;
    }
  const std::set<std::string> keys(argv + 3, argv + argc);
  const std::string d = difference(a, b, "", keys);
  if (!d.empty()) {
    std::cout << "differ at " << d << "\n";
    return 1;
  }
  std::cout << "same (" << a.size() << " top-level entries)\n";
  return 0;
}
