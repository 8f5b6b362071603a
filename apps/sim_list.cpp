// needs: sim
// rynn sim list [--json]: the benchmark's suites and tasks.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "sim/env.h"

RYNN_COMMAND("sim list", "list the simulated benchmark's suites and tasks",
             "usage: rynn sim list [--json]\n\n"
             "Lists every suite (spatial, object, goal, long: the LIBERO-style Panda suites; so100_*: the SO100-style\n"
             "arm's tasks) with each task's id, name, step limit and language instruction.\n"
             "  --json   one JSON object: {\"suites\":[{\"name\":..,\"tasks\":[{\"id\",\"name\",\"instruction\",\"max_steps\"}]}]}",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("sim list", argv, {}, {"--json"});
               nlohmann::json j;
               j["suites"] = nlohmann::json::array();
               for (const auto& s : rynn::sim::suite_names()) {
                 nlohmann::json suite = {{"name", s}, {"tasks", nlohmann::json::array()}};
                 for (const auto& t : rynn::sim::tasks(s))
                   suite["tasks"].push_back({{"id", t.id}, {"name", t.name}, {"instruction", t.instruction},
                                             {"max_steps", t.max_steps}, {"action_dim", t.action_dim}});
                 j["suites"].push_back(suite);
               }
               if (args.has("--json")) {
                 std::printf("%s\n", j.dump().c_str());
                 return 0;
               }
               for (const auto& s : j["suites"]) {
                 std::printf("%s\n", s["name"].get<std::string>().c_str());
                 for (const auto& t : s["tasks"])
                   std::printf("  %2d  %-40s %4d  %s\n", t["id"].get<int>(), t["name"].get<std::string>().c_str(),
                               t["max_steps"].get<int>(), t["instruction"].get<std::string>().c_str());
               }
               return 0;
             });
