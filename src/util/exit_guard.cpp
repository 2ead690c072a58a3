#include "util/exit_guard.h"

#include <filesystem>
#include <new>
#include <ostream>

#include "util/error.h"

namespace millsim {
namespace {

void internal(std::ostream& err, const std::string& what) {
  err << "millsim: internal error: " << what << "; this is a bug in millsim, please report it with the command line and the input files" << std::endl;
}

}  // namespace

int run_guarded(const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const InputError& e) {
    err << "millsim: error: " << e.what() << std::endl;
    return kExitInput;
  } catch (const OutputError& e) {
    err << "millsim: cannot write: " << e.what() << std::endl;
    return kExitRun;
  } catch (const RunError& e) {
    err << "millsim: run failed: " << e.what() << std::endl;
    return kExitRun;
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

}  // namespace millsim
