#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

namespace semloc {

// A semantic class of the object detector. Ids are small integers (0..63) so that a keypoint's
// set of labels fits in one 64-bit mask (see LabelSet).
struct SemanticClass {
  std::string name;
  int id = 0;
  bool is_static = false;  // long-term static (vents, lights, ...) vs movable (bags, laptops)
};

constexpr int kMaxClassId = 63;

class ClassSet {
 public:
  ClassSet() = default;
  // Throws InputError on duplicate names or ids, or ids outside [0, 63].
  explicit ClassSet(std::vector<SemanticClass> classes);

  // The default ISS set: static handrail, vent, light, hatch, dock, sign; movable cargo_bag,
  // laptop (ids 0..7 in that order).
  static ClassSet defaultIss();

  const std::vector<SemanticClass>& classes() const { return classes_; }
  size_t size() const { return classes_.size(); }
  bool empty() const { return classes_.empty(); }
  const SemanticClass* findByName(const std::string& name) const;
  const SemanticClass* findById(int id) const;
  // Bit mask of the static (or all) class ids.
  uint64_t staticMask() const;
  uint64_t allMask() const;
  uint64_t movableMask() const { return allMask() & ~staticMask(); }

  nlohmann::json toJson() const;
  // Accepts [{"name":..,"id":..,"static":..}, ...] or {"classes": [...]}.
  static ClassSet fromJson(const nlohmann::json& j, const std::string& source);

 private:
  std::vector<SemanticClass> classes_;
};

ClassSet loadClassSet(const std::filesystem::path& path);

}  // namespace semloc
