// SO100-style tasks (the paper's two real-world tasks), each in single-target, multi-target and
// with-distractor settings. Targets: the block must end inside the circle (a flat disc marking on the table);
// strawberries inside the cup. Distractors must not be moved.
#include "sim/task.h"

namespace rynn::sim {

namespace {

ObjectDef thing(const std::string& name, Shape shape, std::array<double, 3> size, std::array<float, 4> rgba,
                double mass, std::array<double, 2> xy, double jitter, bool movable = true) {
  ObjectDef o;
  o.name = name;
  o.shape = shape;
  o.size = size;
  o.rgba = rgba;
  o.mass = mass;
  o.xy = xy;
  o.jitter = jitter;
  o.movable = movable;
  o.yaw_jitter = shape == Shape::kBox ? 0.4 : 0.0;
  return o;
}

TaskDef base(const std::string& suite, int i, const std::string& name, const std::string& instr) {
  TaskDef t;
  t.suite = suite;
  t.name = name;
  t.instruction = instr;
  t.max_steps = 300;
  t.robot = Robot::kSo100;
  t.seed = 777000ULL + static_cast<uint64_t>(suite.size()) * 100 + i;
  return t;
}

}  // namespace

std::vector<TaskDef> so100_suite(const std::string& name) {
  std::vector<TaskDef> s;
  const std::array<float, 4> red = {0.9f, 0.15f, 0.1f, 1}, blue = {0.15f, 0.3f, 0.9f, 1},
                             green = {0.2f, 0.75f, 0.25f, 1}, straw = {0.85f, 0.05f, 0.15f, 1},
                             white = {0.95f, 0.95f, 0.95f, 1}, yellow = {0.95f, 0.85f, 0.2f, 1};
  if (name == "so100_block") {
    // The circle is a static flat disc (1 mm high) the block must rest on, inside its radius.
    auto circle = thing("circle", Shape::kCylinder, {0.05, 0.001, 0}, {0.1f, 0.1f, 0.1f, 1}, 0, {0.18, -0.1}, 0, false);
    for (int v = 0; v < 3; ++v) {
      const char* names[3] = {"block_in_circle", "blocks_in_circle", "block_in_circle_with_distractors"};
      const char* instr[3] = {"place the block inside the circle", "place the blocks inside the circle",
                              "place the red block inside the circle"};
      TaskDef t = base(name, v, names[v], instr[v]);
      t.objects.push_back(circle);
      t.objects.push_back(thing("block", Shape::kBox, {0.014, 0.014, 0.014}, red, 0.03, {0.16, 0.08}, 0.02));
      t.goals.push_back({Goal::kOn, "block", "circle", 0, {-0.015, 0}});
      if (v == 1) {
        t.objects.push_back(thing("block2", Shape::kBox, {0.014, 0.014, 0.014}, red, 0.03, {0.22, 0.03}, 0.015));
        t.goals.push_back({Goal::kOn, "block2", "circle", 0, {0.02, 0}});
        t.max_steps = 500;
      }
      if (v == 2) {
        t.objects.push_back(thing("distractor_a", Shape::kBox, {0.014, 0.014, 0.014}, blue, 0.03, {0.22, 0.1}, 0.01));
        t.objects.push_back(thing("distractor_b", Shape::kBox, {0.014, 0.014, 0.014}, green, 0.03, {0.12, -0.02}, 0.01));
        t.distractors = {"distractor_a", "distractor_b"};
      }
      s.push_back(t);
    }
  } else if (name == "so100_strawberry") {
    for (int v = 0; v < 3; ++v) {
      const char* names[3] = {"strawberry_in_cup", "strawberries_in_cup", "strawberry_in_cup_with_distractors"};
      const char* instr[3] = {"place the strawberry into the cup", "place the strawberries into the cup",
                              "place the strawberry into the cup"};
      TaskDef t = base(name, v, names[v], instr[v]);
      ObjectDef cup = thing("cup", Shape::kBasket, {0.035, 0.035, 0.04}, white, 0.3, {0.18, -0.1}, 0.01);
      cup.yaw_jitter = 0.2;
      t.objects.push_back(cup);
      t.objects.push_back(thing("strawberry", Shape::kCylinder, {0.013, 0.013, 0}, straw, 0.02, {0.15, 0.08}, 0.02));
      t.goals.push_back({Goal::kInside, "strawberry", "cup", 0, {0, 0}});
      if (v == 1) {
        t.objects.push_back(thing("strawberry2", Shape::kCylinder, {0.013, 0.013, 0}, straw, 0.02, {0.21, 0.03}, 0.015));
        t.goals.push_back({Goal::kInside, "strawberry2", "cup", 0, {0, 0}});
        t.max_steps = 500;
      }
      if (v == 2) {
        t.objects.push_back(thing("banana", Shape::kBox, {0.04, 0.012, 0.012}, yellow, 0.03, {0.22, 0.1}, 0.01));
        t.objects.push_back(thing("lemon", Shape::kCylinder, {0.018, 0.018, 0}, yellow, 0.03, {0.11, -0.02}, 0.01));
        t.distractors = {"banana", "lemon"};
      }
      s.push_back(t);
    }
  }
  return s;
}

}  // namespace rynn::sim
