#pragma once
// Tasks as data: the objects of a scene, where they start, the goals that define success, the step limit
// and the instruction. Scenes (scene.cpp), success predicates (goals.cpp) and the scripted expert
// (expert.cpp) are all derived from this description.
#include <array>
#include <string>
#include <vector>

namespace rynn::sim {

constexpr double kTableZ = 0.8;  // height of the table top (m); the table is centred at x = y = 0
constexpr double kSo100BaseX = 0.0;  // the SO100 arm stands at the table's centre, facing +x

enum class Shape {
  kBox,       // size = half-extents (x, y, z)
  kCylinder,  // size = (radius, half-height, -)
  kBasket,    // open box: size = inner half-extents (x, y) and wall height
  kCabinet,   // static box with a drawer that slides out along -y: size = half-extents of the cabinet
  kButton,    // static base with a spring-loaded push button on top: size = (radius, base half-height, -)
};

struct ObjectDef {
  std::string name;      // body name; goals and instructions refer to it
  Shape shape = Shape::kBox;
  std::array<double, 3> size{0.02, 0.02, 0.02};
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.0f};
  double mass = 0.1;     // kg (free objects)
  bool movable = true;   // free joint; otherwise fixed in the world (fixtures, landmarks)
  // Start: nominal table position (x, y) plus uniform jitter, or slot >= 0 -> one of TaskDef::slots (a random
  // permutation per initial state if TaskDef::shuffle_slots, else slot k itself). `on`: an object to start on top of.
  std::array<double, 2> xy{0.0, 0.0};
  int slot = -1;         // -1: use xy; k >= 0: take the k-th slot of the permutation
  double jitter = 0.02;  // +- m
  double yaw = 0.0, yaw_jitter = 0.3;  // rad
  std::string on;
};

// Height of an object's top surface above its body origin, and a radius that bounds it in the plane.
double top_offset(const ObjectDef& o);
double half_height(const ObjectDef& o);
double footprint_radius(const ObjectDef& o);

struct Goal {
  enum Kind {
    kOn,             // obj rests on top of ref (inside ref's footprint, just above its top surface)
    kInside,         // obj is inside the basket ref
    kDrawerOpen,     // the drawer of cabinet ref is pulled out by at least `value` m
    kButtonPressed,  // button ref has been pressed (latched)
    kPushedForward,  // obj's centre moved by > value m in +x (away from the robot) since the episode began
  };
  Kind kind = kOn;
  std::string obj, ref;
  double value = 0.0;
  std::array<double, 2> offset{0.0, 0.0};  // where on ref the expert puts obj (m, from ref's centre)
};

enum class Robot { kPanda, kSo100 };

struct TaskDef {
  std::string suite, name, instruction;
  int max_steps = 300;
  Robot robot = Robot::kPanda;
  std::vector<ObjectDef> objects;
  std::vector<std::array<double, 2>> slots;  // candidate (x, y) positions for objects with slot >= 0
  // true: a new random order of the slots in every initial state; false: object k always starts in slot k (plus
  // its jitter), as LIBERO's BDDL files give each object its own fixed region.
  bool shuffle_slots = true;
  std::vector<Goal> goals;                   // all must hold (in order, for the expert)
  std::vector<std::string> distractors;      // moving one of these (> 2 cm) fails the trial
  unsigned long long seed = 0;               // initial states 0..49 come from this seed
};

const ObjectDef& find_object(const TaskDef& t, const std::string& name);

// The registry: suite names in order, and each suite's tasks (ids 0..n-1).
std::vector<std::string> registered_suites();
const std::vector<TaskDef>& suite_tasks(const std::string& suite);  // throws rynn::Error for an unknown suite

// Suite definitions (suites_*.cpp).
std::vector<TaskDef> spatial_suite();
// Object and Long put the groceries in fixed per-task regions (LIBERO); shuffled = true draws a new slot order in
// every initial state (the suites object_shuffled, long_shuffled, object_pair_shuffled: a visual-search variant).
std::vector<TaskDef> object_suite(bool shuffled = false);
std::vector<TaskDef> goal_suite();
std::vector<TaskDef> long_suite(bool shuffled = false);
std::vector<TaskDef> spatial_pair_suite();  // instruction probes: 2 tasks on one layout (suites_libero.cpp)
std::vector<TaskDef> object_pair_suite(bool shuffled = false);
std::vector<TaskDef> so100_suite(const std::string& name);  // "so100_block", "so100_strawberry"

}  // namespace rynn::sim
