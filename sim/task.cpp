#include "sim/task.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/check.h"

namespace rynn::sim {

double half_height(const ObjectDef& o) {
  switch (o.shape) {
    case Shape::kBox: return o.size[2];
    case Shape::kCylinder: return o.size[1];
    case Shape::kBasket: return 0.0;
    case Shape::kCabinet: return o.size[2];
    case Shape::kButton: return o.size[1];
  }
  return 0.0;
}

double top_offset(const ObjectDef& o) {
  switch (o.shape) {
    case Shape::kBasket: return 0.01;                 // the floor's top
    case Shape::kButton: return o.size[1] + 0.024;   // the cap's top
    default: return half_height(o);
  }
}

double footprint_radius(const ObjectDef& o) {
  switch (o.shape) {
    case Shape::kCylinder:
    case Shape::kButton: return o.size[0];
    case Shape::kCabinet: return std::hypot(o.size[0], o.size[1]) + 0.01;
    case Shape::kBasket: return std::hypot(o.size[0], o.size[1]) + 0.006;
    case Shape::kBox: return std::hypot(o.size[0], o.size[1]);
  }
  return 0.0;
}

const ObjectDef& find_object(const TaskDef& t, const std::string& name) {
  for (const auto& o : t.objects)
    if (o.name == name) return o;
  RYNN_CHECK(false) << "task " << t.suite << "/" << t.name << " has no object '" << name << "'";
  return t.objects.front();
}

namespace {
// The registry, in listing order: each suite's name and tasks (definitions only, built once).
using Registry = std::vector<std::pair<std::string, std::vector<TaskDef>>>;
const Registry& registry() {
  static const Registry all = {
      {"spatial", spatial_suite()},
      {"object", object_suite()},
      {"goal", goal_suite()},
      {"long", long_suite()},
      {"so100_block", so100_suite("so100_block")},
      {"so100_strawberry", so100_suite("so100_strawberry")},
      {"spatial_pair", spatial_pair_suite()},
      {"object_pair", object_pair_suite()},
      {"object_shuffled", object_suite(true)},
      {"long_shuffled", long_suite(true)},
      {"object_pair_shuffled", object_pair_suite(true)},
  };
  return all;
}
}  // namespace

std::vector<std::string> registered_suites() {
  std::vector<std::string> names;
  for (const auto& [name, tasks] : registry()) names.push_back(name);
  return names;
}

const std::vector<TaskDef>& suite_tasks(const std::string& suite) {
  for (const auto& [name, tasks] : registry())
    if (name == suite) return tasks;
  std::string names;
  for (const auto& s : registered_suites()) names += (names.empty() ? "" : ", ") + s;
  throw_error("unknown sim suite '", suite, "' (valid: ", names, ")");
}

}  // namespace rynn::sim
