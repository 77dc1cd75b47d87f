// ellitrack-calibrate: DLT calibration, chessboard intrinsics, format
// conversion and calibration checks. Errors print one line and exit 1.
#include <exception>
#include <iostream>

#include <opencv2/core.hpp>

#include "commands.h"
#include "core/error.h"
#include "io/quiet_logs.h"

int main(int argc, char** argv) {
  ellitrack::io::QuietThirdPartyLogs();
  CLI::App app{"ellitrack-calibrate: calibrate, convert and check camera calibrations (see docs/calibration.md)"};
  app.require_subcommand(1);
  ellitrack::calibrate::AddDltCommand(app);
  ellitrack::calibrate::AddIntrinsicsCommand(app);
  ellitrack::calibrate::AddConvertCommand(app);
  ellitrack::calibrate::AddCheckCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {  // a usage error: one line, exit 1, as every other error
    std::cerr << "ellitrack-calibrate: error: " << e.what() << " (see --help)\n";
    return 1;
  } catch (const ellitrack::Error& e) {
    std::cerr << "ellitrack-calibrate: error: " << e.what() << "\n";
    return 1;
  } catch (const cv::Exception& e) {
    std::cerr << "ellitrack-calibrate: error: OpenCV: " << e.msg << "\n";
    return 1;
  } catch (const std::exception& e) {  // as ellitrack: never an abort
    std::cerr << "ellitrack-calibrate: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
