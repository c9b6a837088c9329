#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semloc/semantic/label_set.h"

namespace semloc {

// A semantic class of the object detector. Ids are small non-negative integers (a LabelSet holds
// any of them; COCO's 80 and larger sets are fine).
struct SemanticClass {
  std::string name;
  int id = 0;
  bool is_static = false;  // long-term static (vents, lights, ...) vs movable (bags, laptops)
};

// The largest class id accepted (a sanity bound: a label set grows with its largest id).
constexpr int kMaxClassId = 4095;

class ClassSet {
 public:
  ClassSet() = default;
  // Throws InputError on duplicate names or ids, or ids outside [0, kMaxClassId].
  explicit ClassSet(std::vector<SemanticClass> classes);

  // The default ISS set: static handrail, vent, light, hatch, dock, sign; movable cargo_bag,
  // laptop (ids 0..7 in that order).
  static ClassSet defaultIss();

  const std::vector<SemanticClass>& classes() const { return classes_; }
  size_t size() const { return classes_.size(); }
  bool empty() const { return classes_.empty(); }
  const SemanticClass* findByName(const std::string& name) const;
  const SemanticClass* findById(int id) const;
  // The static (or all, or movable) class ids.
  LabelSet staticMask() const;
  LabelSet allMask() const;
  LabelSet movableMask() const { return allMask().minus(staticMask()); }

  nlohmann::json toJson() const;
  // Accepts [{"name":..,"id":..,"static":..}, ...] or {"classes": [...]}.
  static ClassSet fromJson(const nlohmann::json& j, const std::string& source);

 private:
  std::vector<SemanticClass> classes_;
};

ClassSet loadClassSet(const std::filesystem::path& path);

}  // namespace semloc
