#include "semloc/semantic/classes.h"

#include <nlohmann/json.hpp>
#include <set>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"

namespace semloc {

ClassSet::ClassSet(std::vector<SemanticClass> classes) : classes_(std::move(classes)) {
  std::set<std::string> names;
  std::set<int> ids;
  for (const auto& c : classes_) {
    if (c.name.empty()) throw InputError("class with an empty name");
    if (c.id < 0 || c.id > kMaxClassId)
      throw InputError("class '" + c.name + "': id " + std::to_string(c.id) + " outside [0, " +
                       std::to_string(kMaxClassId) + "]");
    if (!names.insert(c.name).second) throw InputError("duplicate class name '" + c.name + "'");
    if (!ids.insert(c.id).second)
      throw InputError("duplicate class id " + std::to_string(c.id) + " ('" + c.name + "')");
  }
}

ClassSet ClassSet::defaultIss() {
  return ClassSet({{"handrail", 0, true},
                   {"vent", 1, true},
                   {"light", 2, true},
                   {"hatch", 3, true},
                   {"dock", 4, true},
                   {"sign", 5, true},
                   {"cargo_bag", 6, false},
                   {"laptop", 7, false}});
}

const SemanticClass* ClassSet::findByName(const std::string& name) const {
  for (const auto& c : classes_)
    if (c.name == name) return &c;
  return nullptr;
}

const SemanticClass* ClassSet::findById(int id) const {
  for (const auto& c : classes_)
    if (c.id == id) return &c;
  return nullptr;
}

LabelSet ClassSet::staticMask() const {
  LabelSet m;
  for (const auto& c : classes_)
    if (c.is_static) m.set(c.id);
  return m;
}

LabelSet ClassSet::allMask() const {
  LabelSet m;
  for (const auto& c : classes_) m.set(c.id);
  return m;
}

nlohmann::json ClassSet::toJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : classes_)
    j.push_back({{"name", c.name}, {"id", c.id}, {"static", c.is_static}});
  return j;
}

ClassSet ClassSet::fromJson(const nlohmann::json& j_in, const std::string& source) {
  const nlohmann::json& j = j_in.is_object() && j_in.contains("classes") ? j_in["classes"] : j_in;
  if (!j.is_array()) throw InputError(source + ": classes must be a JSON array");
  std::vector<SemanticClass> out;
  int next_id = 0;
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    SemanticClass c;
    try {
      if (e.is_string()) {  // a bare name list: ids in order, not static
        c.name = e.get<std::string>();
        c.id = next_id;
      } else {
        c.name = e.at("name").get<std::string>();
        c.id = e.contains("id") ? jsonInt(e.at("id"), "id", 0, kMaxClassId) : next_id;
        c.is_static = e.value("static", false);
      }
    } catch (const nlohmann::json::exception& ex) {
      throw InputError(source + ": class entry " + std::to_string(i) + ": " + ex.what());
    } catch (const InputError& ex) {
      throw InputError(source + ": class entry " + std::to_string(i) + ": " + ex.what());
    }
    next_id = c.id + 1;
    out.push_back(c);
  }
  try {
    return ClassSet(std::move(out));
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

ClassSet loadClassSet(const std::filesystem::path& path) {
  const auto j = nlohmann::json::parse(readFile(path), nullptr, false);
  if (j.is_discarded()) throw InputError(path.string() + ": invalid JSON");
  return ClassSet::fromJson(j, path.string());
}

}  // namespace semloc
