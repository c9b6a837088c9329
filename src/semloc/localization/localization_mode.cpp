#include "semloc/localization/localization_mode.h"

#include "semloc/util/error.h"

namespace semloc {

namespace {

const std::vector<std::string> kModeNames = {"baseline", "semantic", "semantic-fallback",
                                             "exclude-movable", "semantic-weighted"};

std::string joinedNames() {
  std::string s;
  for (const std::string& n : kModeNames) s += (s.empty() ? "" : " | ") + n;
  return s;
}

}  // namespace

std::string localizationModeName(LocalizationMode mode) {
  return kModeNames.at(static_cast<size_t>(mode));
}

LocalizationMode localizationModeFromName(const std::string& name) {
  for (size_t i = 0; i < kModeNames.size(); ++i)
    if (kModeNames[i] == name) return static_cast<LocalizationMode>(i);
  throw OptionError("unknown localization mode '" + name + "' (" + joinedNames() + ")");
}

const std::vector<std::string>& localizationModeNames() { return kModeNames; }

ModeStrategy modeStrategy(LocalizationMode mode) {
  ModeStrategy s;
  switch (mode) {
    case LocalizationMode::kBaseline:
      break;
    case LocalizationMode::kExcludeMovable:
      s.mask = ModeStrategy::Mask::kOutsideMovable;
      s.primary = ModeStrategy::Primary::kNotMovable;
      s.non_movable_landmarks = true;
      s.match_set = "non-movable";
      break;
    case LocalizationMode::kSemantic:
      s.mask = ModeStrategy::Mask::kStaticBoxes;
      s.primary = ModeStrategy::Primary::kStaticLabelled;
      s.static_landmarks = true;
      s.match_set = "semantic";
      break;
    case LocalizationMode::kSemanticFallback:
    case LocalizationMode::kSemanticWeighted:
      s.primary = ModeStrategy::Primary::kStaticFirst;
      s.static_landmarks = true;
      s.weighted = true;
      s.retrieve_weighted = true;
      s.fallback = mode == LocalizationMode::kSemanticFallback;
      s.match_set = "weighted";
      break;
  }
  return s;
}

}  // namespace semloc
