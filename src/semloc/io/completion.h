#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace semloc {

// Commands that write a whole folder (synth, demo) remove the folder's completion marker first
// and write it last, so a folder left by a killed run is recognisable: a reader refuses it and
// `demo --reuse` regenerates it. The marker is a small JSON file (what wrote the folder).
inline constexpr const char* kCompletionMarker = "complete.json";

// Removes dir/complete.json (before the folder is (re)written).
void clearCompletion(const std::filesystem::path& dir);

// Writes dir/complete.json atomically (after everything else in the folder).
void markComplete(const std::filesystem::path& dir, const nlohmann::json& content);

bool isComplete(const std::filesystem::path& dir);

// A synthetic dataset (a folder with scene.json, written by synth) must be complete: throws
// InputError naming `dataset_dir` when its marker is missing. Other folders (real recordings)
// pass unchecked.
void requireCompleteDataset(const std::filesystem::path& dataset_dir);

}  // namespace semloc
