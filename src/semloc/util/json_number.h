#pragma once

#include <climits>
#include <nlohmann/json.hpp>
#include <string>

namespace semloc {

// An integer JSON value within [lo, hi]. nlohmann's get<int>() casts a float (1e20, 2.5) or a
// wide integer without a check (undefined behaviour beyond int's range); this refuses them:
// throws InputError(what + ": ...") for a non-integer, a non-number or a value outside [lo, hi].
int jsonInt(const nlohmann::json& v, const std::string& what, int lo = INT_MIN, int hi = INT_MAX);

// j[key] as jsonInt, or `fallback` when j has no `key`.
int jsonIntOr(const nlohmann::json& j, const std::string& key, int fallback,
              const std::string& what, int lo = INT_MIN, int hi = INT_MAX);

}  // namespace semloc
