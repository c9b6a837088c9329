// semloc command-line tool: parses options and calls the library.
#include <spdlog/spdlog.h>

#include <iostream>
#include <opencv2/core/utils/logger.hpp>

#include "commands.h"
#include "semloc/util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"semloc: semantic masking for robust visual localization in changing scenes"};
  app.require_subcommand(1);
  // OpenCV's own error log lines (e.g. the ONNX importer's) would precede semloc's one message.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  app.set_help_all_flag("--help-all", "Show help for all subcommands");
  semloc::cli::registerVersion(app);
  semloc::cli::registerRelpose(app);
  semloc::cli::registerEval(app);
  semloc::cli::registerMap(app);
  semloc::cli::registerSynth(app);
  semloc::cli::registerFeatures(app);
  semloc::cli::registerLocalize(app);
  semloc::cli::registerDemo(app);
  semloc::cli::registerDataset(app);
  semloc::cli::registerDetect(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const semloc::InputError& e) {
    std::cerr << "semloc: error: " << e.what() << "\n";
    return 2;
  } catch (const semloc::OptionError& e) {
    std::cerr << "semloc: invalid option: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "semloc: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
