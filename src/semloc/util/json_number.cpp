#include "semloc/util/json_number.h"

#include <cmath>

#include "semloc/util/error.h"

namespace semloc {

int jsonInt(const nlohmann::json& v, const std::string& what, int lo, int hi) {
  const std::string range = " [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (v.is_number_unsigned()) {
    const auto u = v.get<nlohmann::json::number_unsigned_t>();
    if (hi < 0 || u > static_cast<unsigned long long>(hi))
      throw InputError(what + ": " + v.dump() + " outside" + range);
    return static_cast<int>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<nlohmann::json::number_integer_t>();
    if (i < lo || i > hi) throw InputError(what + ": " + v.dump() + " outside" + range);
    return static_cast<int>(i);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d))
      throw InputError(what + ": " + v.dump() + " is not an integer");
    if (d < lo || d > hi) throw InputError(what + ": " + v.dump() + " outside" + range);
    return static_cast<int>(d);
  }
  throw InputError(what + ": expected an integer, got " + std::string(v.type_name()));
}

int jsonIntOr(const nlohmann::json& j, const std::string& key, int fallback,
              const std::string& what, int lo, int hi) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  return jsonInt(j.at(key), what, lo, hi);
}

}  // namespace semloc
