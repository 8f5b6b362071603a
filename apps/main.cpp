// rynn: one executable, one small file per subcommand (apps/*.cpp registers itself with RYNN_COMMAND).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "apps/command.h"
#include "core/check.h"

using rynn::app::registry;

static void print_help() {
  std::printf("rynn: unified vision-language-action + world models, in C++\n\nusage: rynn <command> [options]\n\n");
  for (auto& [name, c] : registry()) std::printf("  %-22s %s\n", name.c_str(), c.summary.c_str());
  std::printf("\nrynn <command> --help shows a command's options.\n");
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_help();
    return args.empty() ? 2 : 0;
  }
  // Longest match of up to two words: "sim gen" before "sim".
  const rynn::app::Command* cmd = nullptr;
  size_t used = 0;
  if (args.size() >= 2 && registry().count(args[0] + " " + args[1])) {
    cmd = &registry()[args[0] + " " + args[1]];
    used = 2;
  } else if (registry().count(args[0])) {
    cmd = &registry()[args[0]];
    used = 1;
  }
  if (!cmd) {
    // A group name alone ("rynn sim") lists its subcommands.
    bool group = false;
    for (auto& [name, c] : registry())
      if (name.rfind(args[0] + " ", 0) == 0) {
        if (!group) std::fprintf(stderr, "rynn %s: choose a subcommand:\n", args[0].c_str());
        std::fprintf(stderr, "  %-22s %s\n", name.c_str(), c.summary.c_str());
        group = true;
      }
    if (!group) std::fprintf(stderr, "rynn: unknown command '%s' (see rynn --help)\n", args[0].c_str());
    return 2;
  }
  std::vector<std::string> rest(args.begin() + used, args.end());
  for (auto& a : rest)
    if (a == "--help" || a == "-h") {
      std::printf("%s\n", cmd->usage.c_str());
      return 0;
    }
  try {
    return cmd->run(rest);
  } catch (const rynn::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 3;
  }
}
