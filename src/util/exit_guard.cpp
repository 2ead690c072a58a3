#include "util/exit_guard.h"

#include <filesystem>
#include <new>
#include <ostream>

#include "run/interrupt.h"
#include "util/error.h"

namespace millsim {
namespace {

void internal(std::ostream& err, const std::string& what) {
  err << "millsim: internal error: " << what << "; this is a bug in millsim, please report it with the command line and the input files" << std::endl;
}

/// How the same command goes on from where a stop left it.
const char* kContinue = "run the same command again to go on (a sweep keeps its finished runs and resumes a stopped one from its checkpoint)";

int guarded(const std::function<int()>& body, std::ostream& err, const std::string& program) {
  try {
    return body();
  } catch (const InputError& e) {
    err << "millsim: error: " << e.what() << std::endl;
    return kExitInput;
  } catch (const OutputError& e) {
    err << "millsim: cannot write: " << e.what() << std::endl;
    return kExitRun;
  } catch (const RunError& e) {
    if (interrupt_requested()) {
      // What a stop made fail (a child it ended, the run it interrupted) is the stop, not a failure.
      err << program << ": interrupted (" << interrupt_signal_name() << ") during: " << e.what() << "\n  " << kContinue << std::endl;
      return interrupted_exit_status();
    }
    // An external tool's failure (ToolError) is not the run's: a status of its own.
    const bool tool = dynamic_cast<const ToolError*>(&e) != nullptr;
    err << (tool ? "millsim: tool failed: " : "millsim: run failed: ") << e.what() << std::endl;
    return tool ? kExitTool : kExitRun;
  } catch (const std::filesystem::filesystem_error& e) {
    const std::string p = e.path1().empty() ? std::string("<no path>") : e.path1().string();
    err << "millsim: error: " << p << ": " << e.code().message() << " (" << e.what() << "); allowed: a path that exists and can be read or written"
        << std::endl;
    return kExitInput;
  } catch (const std::bad_alloc&) {
    internal(err, "out of memory (a bound on the work an input implies is missing)");
    return kExitInternal;
  } catch (const std::exception& e) {
    internal(err, e.what());
    return kExitInternal;
  } catch (...) {
    internal(err, "an exception of unknown type");
    return kExitInternal;
  }
}

}  // namespace

int run_guarded(const std::function<int()>& body, std::ostream& err, const std::string& program) {
  const int status = guarded(body, err, program);
  if (!interrupt_requested() || status == interrupted_exit_status()) return status;
  if (status == kExitOk) {
    // It came as the work ended (a figure, a report): what the command makes is written, but for what a
    // child it stopped was drawing.
    err << program << ": interrupted (" << interrupt_signal_name() << ") as it ended: its outputs are written (a figure or animation drawn "
        << "then may be missing)" << std::endl;
    return interrupted_exit_status();
  }
  if (status == kExitRun) {
    err << program << ": interrupted (" << interrupt_signal_name() << ")\n  " << kContinue << std::endl;
    return interrupted_exit_status();
  }
  if (status == kExitInterrupted || status == kExitTerminated || status == 128 + 1) return interrupted_exit_status();  // 128 + SIGHUP
  return status;
}

}  // namespace millsim
