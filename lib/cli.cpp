#include "cli.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>

#include "particle_io.hpp"
#include "version.hpp"

namespace sj {

Cli::Cli(std::string tool, std::string synopsis, std::string description)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), description_(std::move(description)) {
  flag("help", "print this help and exit", 'h');
  flag("version", "print the version and exit");
  option("log-format", "FMT", "text", "stderr log lines as 'text' or 'jsonl'");
  flag("progress", "show progress even when stderr is not a terminal");
  flag("no-progress", "never show progress");
  flag("reproducible",
       "leave wall-clock times out of the output file, so equal runs give equal bytes "
       "(also when SOURCE_DATE_EPOCH is set)");
}

Cli& Cli::option(const std::string& name, const std::string& metavar, const std::string& def, const std::string& help,
                 char short_name) {
  declare({name, metavar, def, help, short_name, false, false, def, false, {}, {}});
  return *this;
}
Cli& Cli::flag(const std::string& name, const std::string& help, char short_name) {
  declare({name, "", "", help, short_name, true, false, "", false, {}, {}});
  return *this;
}
// Declared at start-up, so a name or short name given twice fails every run of the tool.
void Cli::declare(Opt o) {
  for (const Opt& p : opts_)
    if (p.name == o.name || std::count(p.aliases.begin(), p.aliases.end(), o.name) ||
        (o.short_name && p.short_name == o.short_name))
      throw InternalError("option --" + o.name + " is declared twice");
  opts_.push_back(std::move(o));
}

Cli& Cli::physics_option(const std::string& name, const std::string& metavar, const std::string& def,
                         const std::string& help) {
  option(name, metavar, def, help);
  opts_.back().physics = true;
  return *this;
}
Cli& Cli::physics_flag(const std::string& name, const std::string& help) {
  flag(name, help);
  opts_.back().physics = true;
  return *this;
}
std::vector<std::string> Cli::physics_options() const {
  std::vector<std::string> names;
  for (const Opt& o : opts_)
    if (o.physics) names.push_back(o.name);
  return names;
}
// Another spelling of option `name`: listed in its help (alias) or, deprecated, accepted with
// a warning and left out of the help.
Cli& Cli::add_spelling(const std::string& alias, const std::string& name, bool deprecated) {
  for (const Opt& o : opts_)
    if (o.name == alias || std::count(o.aliases.begin(), o.aliases.end(), alias) ||
        std::count(o.deprecated.begin(), o.deprecated.end(), alias))
      throw InternalError("option --" + alias + " is declared twice");
  for (Opt& o : opts_)
    if (o.name == name) {
      (deprecated ? o.deprecated : o.aliases).push_back(alias);
      return *this;
    }
  throw InternalError("alias --" + alias + " of an option --" + name + " that was never declared");
}
Cli& Cli::alias(const std::string& alias, const std::string& name) { return add_spelling(alias, name, false); }
Cli& Cli::deprecated_alias(const std::string& alias, const std::string& name) {
  return add_spelling(alias, name, true);
}
Cli& Cli::example(const std::string& text) {
  examples_.push_back(text);
  return *this;
}
Cli& Cli::positional(const std::string& metavar, const std::string& help, bool many) {
  positionals_.emplace_back(metavar, help);
  many_positionals_ |= many;
  return *this;
}
Cli& Cli::output_options() {
  option("output", "PATH", "-", "output file; '-' or absent means stdout", 'o');
  option("format", "FMT", "auto",
         "output format: h5md, xyz (extended XYZ), lammps-data (atom_style sphere), or auto (by extension: .xyz, "
         ".data/.lmp, else h5md)");
  return *this;
}

Cli& Cli::input_options() {
  flag("allow-incomplete", "accept an unfinished state (an interrupted or unconverged run, marked incomplete)");
  return *this;
}

const Cli::Opt& Cli::find(const std::string& name) const {
  for (const Opt& o : opts_)
    if (o.name == name) return o;
  throw InternalError("option --" + name + " was never declared");
}

bool Cli::parse(int argc, char** argv) {
  for (int i = 0; i < argc; ++i) command_line_ += (i ? " " : "") + std::string(argv[i]);
  bool only_positional = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (only_positional || a == "-" || a.size() < 2 || a[0] != '-') {
      args_.push_back(a);
      continue;
    }
    if (a == "--") {
      only_positional = true;
      continue;
    }
    Opt* hit = nullptr;
    std::string value;
    bool has_value = false;
    if (a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2);
      const size_t eq = name.find('=');
      if (eq != std::string::npos) value = name.substr(eq + 1), name = name.substr(0, eq), has_value = true;
      for (Opt& o : opts_)
        if (o.name == name || std::count(o.aliases.begin(), o.aliases.end(), name)) hit = &o;
      for (Opt& o : opts_)
        if (!hit && std::count(o.deprecated.begin(), o.deprecated.end(), name)) {
          hit = &o;
          std::cerr << tool_ << ": warning: --" << name << " is deprecated: use --" << o.name << "\n";
        }
      if (!hit) throw UsageError("unknown option '" + a + "' (see " + tool_ + " --help)");
    } else {
      if (a.size() != 2) {  // -o3.h5 style is not supported; keep it simple
        for (Opt& o : opts_)
          if (o.short_name == a[1] && !o.is_flag) hit = &o, value = a.substr(2), has_value = true;
      } else {
        for (Opt& o : opts_)
          if (o.short_name == a[1]) hit = &o;
      }
      if (!hit) throw UsageError("unknown option '" + a + "' (see " + tool_ + " --help)");
    }
    if (hit->is_flag) {
      if (has_value) throw UsageError("option --" + hit->name + " takes no value");
      hit->given = true;
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) throw UsageError("option --" + hit->name + " needs a value (" + hit->metavar + ")");
      value = argv[++i];
    }
    hit->value = value;
    hit->given = true;
  }
  if (has("help")) {
    print_help();
    return false;
  }
  if (has("version")) {
    std::cout << tool_ << " " << version_string() << "\n";
    return false;
  }
  const size_t max_pos = many_positionals_ ? (size_t)-1 : positionals_.size();
  if (args_.size() > max_pos)
    throw UsageError("unexpected argument '" + args_[max_pos] + "' (see " + tool_ + " --help)");
  const std::string lf = str("log-format");
  if (lf != "text" && lf != "jsonl") throw UsageError("--log-format must be text or jsonl");
  return true;
}

bool Cli::has(const std::string& name) const { return find(name).given; }
bool Cli::declared(const std::string& name) const {
  for (const Opt& o : opts_)
    if (o.name == name) return true;
  return false;
}
std::string Cli::str(const std::string& name) const { return find(name).value; }

double Cli::real(const std::string& name) const {
  const std::string v = str(name);
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || end == v.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    throw UsageError("--" + name + ": '" + v + "' is not a finite number");
  return x;
}

long long Cli::integer(const std::string& name) const {
  const std::string v = str(name);
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || end == v.c_str() || *end != '\0' || errno == ERANGE)
    throw UsageError("--" + name + ": '" + v + "' is not an integer");
  return x;
}

double positive_real(const Cli& cli, const std::string& name) {
  const double x = cli.real(name);
  if (!(x > 0)) throw UsageError("--" + name + " must be positive, not " + cli.str(name));
  return x;
}
long long positive_integer(const Cli& cli, const std::string& name) {
  const long long x = cli.integer(name);
  if (x <= 0) throw UsageError("--" + name + " must be a positive integer, not " + cli.str(name));
  return x;
}

namespace {
// Same file: same device and inode when both exist (hard links and ./a vs a included).
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return a == b;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}
}  // namespace

std::vector<std::string> input_files(const Cli& cli) {
  std::vector<std::string> inputs = cli.args();
  if (inputs.empty()) inputs.push_back("-");
  if (std::count(inputs.begin(), inputs.end(), "-") > 1) throw UsageError("stdin ('-') can be read only once");
  for (size_t a = 0; a < inputs.size(); ++a)
    for (size_t b = a + 1; b < inputs.size(); ++b)
      if (inputs[a] != "-" && inputs[b] != "-" && same_file(inputs[a], inputs[b]))
        throw UsageError("'" + inputs[b] + "' is the same file as '" + inputs[a] + "': each input is read once");
  return inputs;
}

void check_outputs(const Cli& cli) {
  std::vector<std::pair<std::string, std::string>> outputs;  // option, path
  for (const char* name : {"output", "series", "table", "trace"}) {
    if (!cli.declared(name)) continue;
    const std::string path = cli.str(name);
    if (path.empty() || path == "-") continue;
    outputs.emplace_back(name, path);
  }
  const bool may_overwrite = !cli.overwrite_flag().empty() && cli.on(cli.overwrite_flag());
  for (size_t k = 0; k < outputs.size(); ++k) {
    const auto& [name, path] = outputs[k];
    struct stat in_st;
    for (const std::string& in : cli.args())
      if (in != "-" && ::stat(in.c_str(), &in_st) == 0 && same_file(in, path) && !(may_overwrite && name == "output"))
        throw UsageError("--" + name + " " + path + " is also an input: refusing to overwrite it");
    // Standard input redirected from the output file (tool -o w.h5 < w.h5): the same check by
    // device and inode, for tools that read stdin (no input named, or '-').
    const std::vector<std::string>& args = cli.args();
    const bool reads_stdin = cli.has_positional() && (args.empty() || std::count(args.begin(), args.end(), "-") > 0);
    struct stat out_st;
    if (reads_stdin && ::fstat(0, &in_st) == 0 && S_ISREG(in_st.st_mode) && ::stat(path.c_str(), &out_st) == 0 &&
        in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino && !(may_overwrite && name == "output"))
      throw UsageError("--" + name + " " + path + " is also the standard input: refusing to overwrite it");
    for (size_t j = 0; j < k; ++j)
      if (same_file(outputs[j].second, path))
        throw UsageError("--" + outputs[j].first + " and --" + name + " both name " + path);
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode)) throw CantCreateError(path, "is a directory");
      if (!S_ISREG(st.st_mode)) continue;  // a device or pipe: written in place
    }
    const size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw CantCreateError(path, "directory " + dir + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw CantCreateError(path, "directory " + dir + " is not writable");
  }
}

void refuse_incomplete(const Cli& cli, const ParticleData& data, const std::string& path) {
  const std::string why = incomplete_state(data);
  if (!why.empty() && !cli.on("allow-incomplete"))
    throw DataError(display_name(path), why + "; finish it (aqs-shear --resume) or pass --allow-incomplete");
}

ParticleData read_input(const Cli& cli, const std::string& path) {
  ParticleData data = read_particles(path);
  refuse_incomplete(cli, data, path);
  return data;
}

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? (double)pages * (double)page : 1e300;  // unknown: no limit
}

bool use_all_frames(const Cli& cli) {
  const std::string frames = cli.str("frames");
  if (frames != "all" && frames != "last") throw UsageError("--frames must be all or last");
  return frames == "all";
}

double contact_tolerance(const Cli& cli) {
  if (!cli.has("tol")) throw UsageError("--tol is required (the contact tolerance; see gofr --find-tol)");
  const double tol = cli.real("tol");
  if (tol < 0) throw UsageError("--tol must be non-negative");
  return tol;
}

json Cli::effective() const {
  json j = json::object();
  for (const Opt& o : opts_) {
    if (o.name == "help" || o.name == "version" || o.name == "progress" || o.name == "no-progress" ||
        o.name == "log-format")
      continue;  // presentation only: they do not change the data
    if (o.is_flag)
      j[o.name] = o.given;
    else
      j[o.name] = o.value;
  }
  j["inputs"] = args_;
  return j;
}

void Cli::print_help() const {
  std::cout << "Usage: " << tool_ << " " << synopsis_ << "\n\n" << description_ << "\n";
  if (!positionals_.empty()) {
    std::cout << "\nArguments:\n";
    for (const auto& [m, h] : positionals_) std::printf("  %-22s %s\n", m.c_str(), h.c_str());
  }
  std::cout << "\nOptions:\n";
  for (const Opt& o : opts_) {
    std::string left = o.short_name ? std::string("-") + o.short_name + ", " : "    ";
    left += "--" + o.name + (o.is_flag ? "" : " " + o.metavar);
    std::string help = o.help;
    if (!o.is_flag && !o.def.empty()) help += " [" + o.def + "]";
    for (const std::string& a : o.aliases) help += " (also --" + a + ")";
    std::printf("  %-26s %s\n", left.c_str(), help.c_str());
  }
  std::cout << "\nExit status:\n"
               "  0 ok; 1 could not complete as asked (no convergence, unstable request refused);\n"
               "  2 usage error; 65 bad input data; 66 cannot open input; 70 internal error;\n"
               "  73 cannot create output; 74 cannot write output.\n"
               "  Errors are one line on stderr: '"
            << tool_ << ": error: FILE: what'. On success the last stderr line is a JSON run summary.\n";
  if (!examples_.empty()) {
    std::cout << "\nExamples:\n";
    for (const auto& e : examples_) std::cout << "  " << e << "\n";
  }
}

// ---------------- Run ----------------

Run::Run(const Cli& cli) : cli_(cli), start_(std::chrono::steady_clock::now()) {
  progress_ = cli.has("progress") || (!cli.has("no-progress") && isatty(2));
  jsonl_ = cli.str("log-format") == "jsonl";
  reproducible_ = cli.has("reproducible") || std::getenv("SOURCE_DATE_EPOCH") != nullptr;
}

double Run::wall_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

json Run::record(const json& result) const {
  json r;
  r["tool"] = cli_.tool();
  r["version"] = version_number();
  r["git"] = git_revision();
  r["command"] = cli_.command_line();
  r["options"] = cli_.effective();
  r["result"] = result;
  return r;
}

void Run::stamp(ParticleData& out, const ParticleData* input, json result) const {
  out.provenance = input ? input->provenance : json::array();
  if (!reproducible_) result["wall_s"] = wall_seconds();
  json r = record(result);
  if (input) r["input"] = input->source;
  out.provenance.push_back(r);
}

void Run::log(const std::string& msg) const {
  if (jsonl_)
    std::cerr << json{{"tool", cli_.tool()}, {"log", msg}}.dump() << "\n";
  else
    std::cerr << cli_.tool() << ": " << msg << "\n";
}

namespace {
std::string duration(double s) {
  char buf[32];
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}
}  // namespace

void Run::progress(const std::string& msg, double fraction) const {
  if (!progress_) return;
  static const bool tty = isatty(2);
  static double last = -1e9;
  const double now = wall_seconds();
  if (now - last < (tty ? 0.2 : 10.0)) return;
  last = now;
  std::string line = cli_.tool() + ": " + msg;
  if (fraction >= 0 && fraction <= 1) {
    char pct[16];
    std::snprintf(pct, sizeof pct, "  %.1f%%", 100 * fraction);
    line += pct;
    if (fraction > 0) line += "  ETA " + duration(now * (1 - fraction) / fraction);
  }
  if (tty)
    std::cerr << "\r" << line << "\033[K" << std::flush;
  else
    std::cerr << line << "\n" << std::flush;
}

namespace {
// One line of words for a person at a terminal: the status, the wall time, the work's scalar
// results (the verdict, phi, Z, mu, ... first) and the error measure's numbers.
std::string in_words(const std::string& tool, const std::string& status, double wall, const json& work,
                     const json& error) {
  auto value = [](const json& v) -> std::string {
    if (v.is_null()) return "-";
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v.get<double>());
    return b;
  };
  // A scalar, or a {mean, stderr} pair (the analyses' averages) as "mean +- stderr".
  auto shown = [](const json& v) { return !v.is_structured() || (v.is_object() && v.contains("mean")); };
  auto text = [&](const json& v) {
    if (!v.is_object()) return value(v);
    const bool err = v.contains("stderr") && v["stderr"].is_number() && std::isfinite(v["stderr"].get<double>());
    return value(v["mean"]) + (err ? " +- " + value(v["stderr"]) : "");
  };
  auto scalars = [&](const json& j, const std::vector<std::string>& first, size_t most) {
    std::vector<std::string> keys, parts;
    if (!j.is_object()) return std::string();
    for (const std::string& k : first)
      if (j.contains(k) && shown(j[k])) keys.push_back(k);
    for (auto it = j.begin(); it != j.end(); ++it)
      if (shown(it.value()) && it.key() != "measure" && std::find(keys.begin(), keys.end(), it.key()) == keys.end())
        keys.push_back(it.key());
    for (size_t k = 0; k < keys.size() && k < most; ++k) parts.push_back(keys[k] + " " + text(j[keys[k]]));
    std::string out;
    for (const std::string& p : parts) out += (out.empty() ? "" : ", ") + p;
    return out;
  };
  char t[32];
  std::snprintf(t, sizeof t, "%.3g s", wall);
  std::string line = tool + ": " + status + " in " + t;
  const std::string w = scalars(work, {"verdict", "state", "phi", "phi_j", "Z", "contact_number", "mu", "n"}, 8);
  const std::string e = scalars(error, {"Z", "Z_non_rattler", "rattler_fraction"}, 5);
  if (!w.empty()) line += ": " + w;
  if (!e.empty()) line += "; error: " + e;
  return line;
}
}  // namespace

void Run::summary(const json& work, const json& error, const std::string& status) const {
  const bool tty = isatty(2);
  if (progress_ && tty) std::cerr << "\r\033[K";  // clear the progress line (terminals only)
  // On a terminal, the result in words first; the JSON line stays last for scripts.
  if (tty) std::cerr << in_words(cli_.tool(), status, wall_seconds(), work, error) << "\n";
  json s;
  s["tool"] = cli_.tool();
  s["version"] = version_string();
  s["status"] = status;
  s["wall_s"] = wall_seconds();
  s["work"] = work;
  s["error"] = error;
  std::cerr << s.dump() << "\n";
}

int run_tool(Cli& cli, int argc, char** argv, const std::function<void(Run&)>& body) {
  // A closed pipe downstream must surface as a write error (exit 74), not SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  const std::string& tool = cli.tool();
  try {
    if (!cli.parse(argc, argv)) {
      if (std::fflush(stdout) != 0 || std::ferror(stdout)) return kExitIoErr;
      return kExitOk;
    }
    check_outputs(cli);
    Run run(cli);
    body(run);
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::cerr << tool << ": error: <stdout>: write failed\n";
      return kExitIoErr;
    }
    return kExitOk;
  } catch (const Error& e) {
    std::fflush(stdout);
    std::cerr << tool << ": error: " << e.line() << "\n";
    return e.code();
  } catch (const std::bad_alloc&) {
    std::cerr << tool << ": error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: internal: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace sj
