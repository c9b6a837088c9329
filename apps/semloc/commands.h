#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "semloc/features/extractor.h"

namespace semloc::cli {

// Each subcommand file registers its subcommand; the callback it installs does the work and
// throws semloc::InputError / OptionError on bad input (main maps them to exit code 2).
void registerVersion(CLI::App& app);
void registerRelpose(CLI::App& app);
void registerEval(CLI::App& app);
void registerMap(CLI::App& app);  // map build | info | prune, vocab train
void registerSynth(CLI::App& app);
void registerFeatures(CLI::App& app);
void registerLocalize(CLI::App& app);
void registerDemo(CLI::App& app);

// Parses --dynamic MIN:MAX into the extractor options (0 < MIN <= MAX); throws OptionError.
void parseDynamic(const std::string& text, ExtractorOptions* o);
// Splits a comma-separated list, dropping empty items.
std::vector<std::string> splitList(const std::string& s);

// A progress reporter that draws "label done/total" on a terminal (stderr) and is silent
// when stderr is not a terminal.
std::function<void(size_t, size_t)> terminalProgress(const std::string& label);

}  // namespace semloc::cli
