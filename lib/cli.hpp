// The command-line contract shared by every tool (see README "Command-line contract"):
// --help, --version, -o, --format, --log-format, --progress/--no-progress,
// --reproducible, one-line errors, exit codes from errors.hpp, and the one-line JSON
// run summary on stderr. A tool declares its options, then calls run_tool().
#pragma once
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "errors.hpp"
#include "particles.hpp"

namespace sj {

class Cli {
 public:
  Cli(std::string tool, std::string synopsis, std::string description);
  // A valued option: --name VALUE (or --name=VALUE). `def` empty means "no default".
  Cli& option(const std::string& name, const std::string& metavar, const std::string& def, const std::string& help,
              char short_name = 0);
  // A boolean switch.
  Cli& flag(const std::string& name, const std::string& help, char short_name = 0);
  // The same, marked as a physics option: one that fixes the result of a run chain, so a
  // --resume takes it from the interrupted run and refuses it on the command line.
  Cli& physics_option(const std::string& name, const std::string& metavar, const std::string& def,
                      const std::string& help);
  Cli& physics_flag(const std::string& name, const std::string& help);
  // Names of the options marked physics, in declaration order.
  std::vector<std::string> physics_options() const;
  // Another spelling of a declared option (kept for scripts): --alias VALUE sets `name`.
  // Listed in the help of `name`.
  Cli& alias(const std::string& alias, const std::string& name);
  // An old spelling that still works but warns (one line on stderr) and is not in the help:
  // for an option renamed because another tool uses the name for something else (issue 29.3).
  Cli& deprecated_alias(const std::string& alias, const std::string& name);
  // Usage text extras.
  Cli& example(const std::string& text);
  Cli& positional(const std::string& metavar, const std::string& help, bool many = false);
  bool has_positional() const { return !positionals_.empty(); }  // the tool reads inputs (stdin without one)
  // The shared output options: -o, --format.
  Cli& output_options();
  // The outputs (-o, --series, --table, --trace) are checked before the run (check_outputs):
  // one that is also an input is refused unless this switch (e.g. aqs-shear --resume) is on.
  Cli& output_may_overwrite_input_with(const std::string& flag) {
    overwrite_flag_ = flag;
    return *this;
  }
  const std::string& overwrite_flag() const { return overwrite_flag_; }
  // The shared input option of every reading tool: --allow-incomplete (see read_input).
  Cli& input_options();

  // Parses argv. Returns false when --help or --version was handled (exit 0).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;  // given on the command line (or a switch set)
  bool declared(const std::string& name) const;
  std::string str(const std::string& name) const;
  double real(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool on(const std::string& name) const { return has(name); }
  const std::vector<std::string>& args() const { return args_; }
  std::string input() const { return args_.empty() ? "-" : args_[0]; }

  // Every option with its effective value, for provenance.
  json effective() const;
  std::string command_line() const { return command_line_; }
  const std::string& tool() const { return tool_; }
  void print_help() const;

 private:
  struct Opt {
    std::string name, metavar, def, help;
    char short_name;
    bool is_flag;
    bool given = false;
    std::string value;
    bool physics = false;
    std::vector<std::string> aliases;
    std::vector<std::string> deprecated;  // old spellings: accepted with a warning, not in the help
  };
  const Opt& find(const std::string& name) const;
  void declare(Opt o);
  Cli& add_spelling(const std::string& alias, const std::string& name, bool deprecated);
  std::string tool_, synopsis_, description_, command_line_;
  std::vector<std::string> examples_;
  std::vector<std::pair<std::string, std::string>> positionals_;
  bool many_positionals_ = false;
  std::vector<Opt> opts_;
  std::vector<std::string> args_;
  std::string overwrite_flag_;
};

// The record of one run: provenance for the output file, logs, the closing summary.
class Run {
 public:
  explicit Run(const Cli& cli);
  // Provenance record of this run: tool, version, git, command, options, seed.
  json record(const json& result) const;
  // Copies the input's provenance chain into `out`, then appends this run's record
  // with `result` (work done, error measure, and wall time unless --reproducible).
  void stamp(ParticleData& out, const ParticleData* input, json result) const;
  // Informational line on stderr (text, or JSON lines with --log-format jsonl).
  void log(const std::string& msg) const;
  // Progress on a terminal only (or when forced with --progress). On a terminal: one line
  // rewritten in place, with the percentage and an ETA when `fraction` (done, 0..1) is given;
  // elsewhere (forced into a file or pipe): plain lines, no carriage returns or escape codes,
  // at most one every 10 s. At most 5 updates a second either way.
  void progress(const std::string& msg, double fraction = -1) const;
  bool progress_enabled() const { return progress_; }
  double wall_seconds() const;
  // The one-line JSON summary on stderr: tool, version, status, wall_s, work, error.
  void summary(const json& work, const json& error, const std::string& status = "ok") const;
  const Cli& cli() const { return cli_; }

 private:
  const Cli& cli_;
  std::chrono::steady_clock::time_point start_;
  bool progress_, jsonl_, reproducible_;
};

// Runs body(run) after parsing; maps exceptions to "tool: error: ..." and exit codes.
int run_tool(Cli& cli, int argc, char** argv, const std::function<void(Run&)>& body);

// Parse helpers with one-line messages naming the option.
double positive_real(const Cli& cli, const std::string& name);
long long positive_integer(const Cli& cli, const std::string& name);
// The contact tolerance --tol shared by the contact analyses (fabric, percolate):
// required, finite, non-negative.
double contact_tolerance(const Cli& cli);
// The input files of the analyses: the positional arguments, or "-" when there are none;
// stdin may appear once.
std::vector<std::string> input_files(const Cli& cli);
// Reads a particle file (read_particles) and refuses an unfinished state, one whose last
// provenance record says its run did not complete (an interrupted or unconverged aqs-shear
// checkpoint), with DataError naming the file, unless --allow-incomplete was given.
ParticleData read_input(const Cli& cli, const std::string& path);
// The same check on data already read from `path` (sj-convert --info describes an unfinished
// state; its conversions refuse it).
void refuse_incomplete(const Cli& cli, const ParticleData& data, const std::string& path);
// Checked before any work (run_tool does it): every output path given (-o, --series, --table,
// --trace; "-" is stdout) is refused when it names an input file (UsageError: the input would
// be destroyed) or two outputs name one file, and its directory must exist and be writable
// (CantCreateError naming the path), so an unwritable path fails at once, not after the run.
void check_outputs(const Cli& cli);
// The machine's physical memory in bytes (for up-front refusals of runs that cannot fit).
double physical_memory_bytes();
// --frames: true for "all", false for "last"; UsageError otherwise.
bool use_all_frames(const Cli& cli);

}  // namespace sj
