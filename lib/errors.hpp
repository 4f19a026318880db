// Typed errors and the one exit-code table shared by every shearjam tool.
//
// Library code never calls exit(): it throws one of these, and each tool's main()
// (through run_tool() in cli.hpp) prints "tool: error: FILE: what" and returns code().
// The numbers follow /usr/include/sysexits.h where one fits.
#pragma once
#include <stdexcept>
#include <string>

namespace sj {

enum ExitCode : int {
  kExitOk = 0,
  kExitNotDone = 1,      // could not complete as asked: no convergence, unstable request refused
  kExitUsage = 2,        // bad command line: unknown option, bad value, impossible request
  kExitDataErr = 65,     // input data is wrong: NaN, overlaps, truncated, missing groups
  kExitNoInput = 66,     // input cannot be opened
  kExitCantCreate = 73,  // output cannot be created
  kExitIoErr = 74,       // output cannot be written (disk full, broken pipe)
  kExitInternal = 70,    // a bug: an invariant of ours failed
};

// Base class: a message and an exit code. `where` names the file (or "-") when known.
class Error : public std::runtime_error {
 public:
  Error(int code, std::string where, const std::string& what)
      : std::runtime_error(what), code_(code), where_(std::move(where)) {}
  int code() const { return code_; }
  const std::string& where() const { return where_; }
  // "FILE: what" or just "what".
  std::string line() const { return where_.empty() ? what() : where_ + ": " + what(); }

 private:
  int code_;
  std::string where_;
};

struct UsageError : Error {
  explicit UsageError(const std::string& what) : Error(kExitUsage, "", what) {}
};
struct DataError : Error {
  DataError(std::string where, const std::string& what) : Error(kExitDataErr, std::move(where), what) {}
};
struct NoInputError : Error {
  NoInputError(std::string where, const std::string& what) : Error(kExitNoInput, std::move(where), what) {}
};
struct CantCreateError : Error {
  CantCreateError(std::string where, const std::string& what) : Error(kExitCantCreate, std::move(where), what) {}
};
struct OutputError : Error {
  OutputError(std::string where, const std::string& what) : Error(kExitIoErr, std::move(where), what) {}
};
// The request is well formed but cannot be carried out (or not stably): we refuse
// instead of returning garbage.
struct NotDoneError : Error {
  explicit NotDoneError(const std::string& what, std::string where = "")
      : Error(kExitNotDone, std::move(where), what) {}
};
struct InternalError : Error {
  explicit InternalError(const std::string& what) : Error(kExitInternal, "", what) {}
};

}  // namespace sj
