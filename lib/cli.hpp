// The command-line contract shared by every tool (see README "Command-line contract"):
// --help, --version, -o, --format, --log-format, --progress/--no-progress,
// --reproducible, one-line errors, exit codes from errors.hpp, and the one-line JSON
// run summary on stderr. A tool declares its options, then calls run_tool().
#pragma once
#include "errors.hpp"
#include "particles.hpp"

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace sj {

class Cli {
 public:
  Cli(std::string tool, std::string synopsis, std::string description);
  // A valued option: --name VALUE (or --name=VALUE). `def` empty means "no default".
  Cli& option(const std::string& name, const std::string& metavar, const std::string& def, const std::string& help,
              char short_name = 0);
  // A boolean switch.
  Cli& flag(const std::string& name, const std::string& help, char short_name = 0);
  // Usage text extras.
  Cli& example(const std::string& text);
  Cli& positional(const std::string& metavar, const std::string& help, bool many = false);
  // The shared output options: -o, --format.
  Cli& output_options();

  // Parses argv. Returns false when --help or --version was handled (exit 0).
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;  // given on the command line (or a switch set)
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
  };
  const Opt& find(const std::string& name) const;
  std::string tool_, synopsis_, description_, command_line_;
  std::vector<std::string> examples_;
  std::vector<std::pair<std::string, std::string>> positionals_;
  bool many_positionals_ = false;
  std::vector<Opt> opts_;
  std::vector<std::string> args_;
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
// --frames: true for "all", false for "last"; UsageError otherwise.
bool use_all_frames(const Cli& cli);

}  // namespace sj
