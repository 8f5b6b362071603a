#pragma once
// The `rynn` command line: each subcommand lives in its own file under apps/ and registers itself with
// RYNN_COMMAND. Every subcommand has --help; errors are rynn::Error, printed by main as one line.
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rynn::app {

struct Command {
  std::string name;     // "sim gen", "bench gemm", ...
  std::string summary;  // one line for `rynn --help`
  std::string usage;    // full text for `rynn <name> --help`
  std::function<int(const std::vector<std::string>& args)> run;  // args after the command name
};

std::map<std::string, Command>& registry();

struct Registrar {
  explicit Registrar(Command c);
};

// Small argument parser: --flag value, --flag=value, --switch, and positionals. Unknown flags are errors.
class Args {
 public:
  // known: flags that take a value; switches: flags without a value.
  Args(const std::string& cmd, const std::vector<std::string>& argv, const std::vector<std::string>& known,
       const std::vector<std::string>& switches = {});
  bool has(const std::string& flag) const;
  std::string get(const std::string& flag, const std::string& def) const;
  std::string require(const std::string& flag) const;
  long get_int(const std::string& flag, long def) const;
  double get_double(const std::string& flag, double def) const;
  // A comma-separated list of integers ("0,3"); empty when the flag is absent.
  std::vector<long> get_int_list(const std::string& flag) const;
  // The same, each value checked to lie in lo..hi: else "rynn CMD: FLAG: <range> lo..hi, got v", range naming
  // what the values index (e.g. "suite 'goal' has tasks").
  std::vector<long> get_int_list(const std::string& flag, long lo, long hi, const std::string& range) const;
  const std::vector<std::string>& positional() const { return pos_; }

 private:
  std::string cmd_;
  std::map<std::string, std::string> kv_;
  std::vector<std::string> pos_;
};

}  // namespace rynn::app

#define RYNN_CONCAT_(a, b) a##b
#define RYNN_CONCAT(a, b) RYNN_CONCAT_(a, b)
#define RYNN_COMMAND(...) static ::rynn::app::Registrar RYNN_CONCAT(rynn_cmd_, __LINE__)(::rynn::app::Command{__VA_ARGS__})
