// The four LIBERO-style suites (Spatial, Object, Goal, Long), 10 tasks each, as data.
// Table coordinates: x towards the front camera (away from the robot), y to the image's right; the table top
// is at z = kTableZ. "left"/"front"/"behind" in instructions are as seen from the front camera.
#include <algorithm>
#include <map>

#include "sim/task.h"

namespace rynn::sim {

namespace {

using XY = std::array<double, 2>;

ObjectDef box(const std::string& name, std::array<double, 3> half, std::array<float, 4> color, double mass) {
  ObjectDef o;
  o.name = name;
  o.shape = Shape::kBox;
  o.size = half;
  o.rgba = color;
  o.mass = mass;
  return o;
}
ObjectDef cylinder(const std::string& name, double r, double hh, std::array<float, 4> color, double mass) {
  ObjectDef o;
  o.name = name;
  o.shape = Shape::kCylinder;
  o.size = {r, hh, 0};
  o.rgba = color;
  o.mass = mass;
  o.yaw_jitter = 0.0;
  return o;
}
ObjectDef at(ObjectDef o, XY xy, double jitter = 0.02) {
  o.xy = xy;
  o.jitter = jitter;
  return o;
}
ObjectDef in_slot(ObjectDef o, int slot, double jitter = 0.015) {
  o.slot = slot;
  o.jitter = jitter;
  return o;
}
ObjectDef on(ObjectDef o, const std::string& base) {
  o.on = base;
  return o;
}
ObjectDef fixed(ObjectDef o) {
  o.movable = false;
  return o;
}

Goal place(const std::string& obj, const std::string& ref, XY offset = {0, 0}) {
  return {Goal::kOn, obj, ref, 0.0, offset};
}
Goal into(const std::string& obj, const std::string& basket, XY offset = {0, 0}) {
  return {Goal::kInside, obj, basket, 0.0, offset};
}
Goal open_drawer(const std::string& cabinet) { return {Goal::kDrawerOpen, "", cabinet, 0.07, {0, 0}}; }
Goal press(const std::string& button) { return {Goal::kButtonPressed, "", button, 0.0, {0, 0}}; }
Goal push_front(const std::string& obj, double by) { return {Goal::kPushedForward, obj, "", by, {0, 0}}; }

TaskDef task(const std::string& suite, int i, const std::string& name, const std::string& instr, int max_steps) {
  TaskDef t;
  t.suite = suite;
  t.name = name;
  t.instruction = instr;
  t.max_steps = max_steps;
  uint64_t h = 1469598103934665603ULL;  // FNV-1a of the suite name: the same on every machine
  for (char c : suite) h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ULL;
  t.seed = h % 1000000007ULL * 100 + i;
  return t;
}

// --- shared objects ---
const std::array<float, 4> kBlack = {0.08f, 0.08f, 0.09f, 1};
ObjectDef bowl(const std::string& n) { return cylinder(n, 0.032, 0.022, kBlack, 0.15); }
ObjectDef plate() { return cylinder("plate", 0.065, 0.008, {0.95f, 0.95f, 0.92f, 1}, 0.3); }
ObjectDef ramekin() { return cylinder("ramekin", 0.03, 0.02, {0.9f, 0.8f, 0.6f, 1}, 0.5); }
ObjectDef cookie_box() { return box("cookie_box", {0.05, 0.035, 0.02}, {0.85f, 0.35f, 0.15f, 1}, 0.4); }
ObjectDef wooden_cabinet() {
  ObjectDef o = box("wooden_cabinet", {0.06, 0.06, 0.045}, {0.45f, 0.3f, 0.18f, 1}, 1.0);
  return fixed(at(o, {-0.3, 0.26}, 0));
}
ObjectDef basket() {
  ObjectDef o;
  o.name = "basket";
  o.shape = Shape::kBasket;
  o.size = {0.075, 0.075, 0.06};
  o.rgba = {0.6f, 0.45f, 0.25f, 1};
  o.mass = 0.6;
  o.yaw_jitter = 0.15;
  return o;
}

// The grocery items of the Object suite: name in the instruction, geometry.
struct Item {
  std::string label;
  ObjectDef def;
};
std::vector<Item> groceries() {
  return {
      {"alphabet soup", cylinder("alphabet_soup", 0.025, 0.035, {0.8f, 0.2f, 0.15f, 1}, 0.12)},
      {"cream cheese", box("cream_cheese", {0.035, 0.025, 0.018}, {0.85f, 0.9f, 1.0f, 1}, 0.08)},
      {"salad dressing", cylinder("salad_dressing", 0.02, 0.045, {0.3f, 0.7f, 0.3f, 1}, 0.12)},
      {"bbq sauce", cylinder("bbq_sauce", 0.022, 0.04, {0.35f, 0.18f, 0.1f, 1}, 0.12)},
      {"ketchup", cylinder("ketchup", 0.021, 0.045, {0.95f, 0.1f, 0.1f, 1}, 0.12)},
      {"tomato sauce", cylinder("tomato_sauce", 0.026, 0.03, {0.95f, 0.45f, 0.2f, 1}, 0.12)},
      {"butter", box("butter", {0.035, 0.02, 0.015}, {0.98f, 0.9f, 0.4f, 1}, 0.08)},
      {"milk", box("milk", {0.024, 0.024, 0.05}, {0.97f, 0.97f, 0.97f, 1}, 0.12)},
      {"chocolate pudding", box("chocolate_pudding", {0.03, 0.022, 0.018}, {0.4f, 0.22f, 0.12f, 1}, 0.08)},
      {"orange juice", box("orange_juice", {0.024, 0.024, 0.05}, {1.0f, 0.6f, 0.1f, 1}, 0.12)},
  };
}

// Object-suite scene: basket plus five groceries (the listed ones first) on six slots. As in LIBERO-Object's BDDL
// files, each grocery has its own region: item k starts in slot k, uniform in a 5 cm square (+- 0.025 m), the
// listed (target) item always in slot 0. shuffled: a new slot order in every initial state (+- 0.015 m), so the
// policy has to find the item in the image.
void object_scene(TaskDef& t, const std::vector<int>& items, bool shuffled) {
  auto all = groceries();
  t.objects.push_back(at(basket(), {-0.03, -0.18}, 0.02));
  std::vector<int> chosen = items;
  for (int k = 0; chosen.size() < 5; ++k) {
    int c = (items[0] + 3 + 2 * k) % 10;
    if (std::find(chosen.begin(), chosen.end(), c) == chosen.end()) chosen.push_back(c);
  }
  for (size_t k = 0; k < chosen.size(); ++k)
    t.objects.push_back(in_slot(all[chosen[k]].def, static_cast<int>(k), shuffled ? 0.015 : 0.025));
  t.slots = {{-0.22, 0.0}, {-0.1, 0.06}, {0.03, 0.1}, {-0.22, 0.16}, {-0.08, 0.2}, {0.06, -0.02}};
  t.shuffle_slots = shuffled;
}

// A shuffled suite keeps the plain suite's seeds (task() hashes the plain name), so its initial states and demos
// are those the plain name gave before the fixed regions; only the registry name changes.
void rename_suite(std::vector<TaskDef>& s, const std::string& name) {
  for (TaskDef& t : s) t.suite = name;
}

// Goal-suite scene: cabinet with a drawer, a push button, and plate, bowl, red block, cream cheese on slots.
void goal_scene(TaskDef& t) {
  ObjectDef cab;
  cab.name = "cabinet";
  cab.shape = Shape::kCabinet;
  cab.size = {0.08, 0.08, 0.06};
  cab.rgba = {0.55f, 0.4f, 0.28f, 1};
  cab.movable = false;
  cab.xy = {-0.22, 0.26};
  ObjectDef button;
  button.name = "button";
  button.shape = Shape::kButton;
  button.size = {0.03, 0.015, 0};
  button.rgba = {0.9f, 0.1f, 0.1f, 1};
  button.movable = false;
  button.xy = {0.05, -0.2};
  t.objects = {cab, button};
  t.objects.push_back(in_slot(plate(), 0));
  t.objects.push_back(in_slot(bowl("bowl"), 1));
  t.objects.push_back(in_slot(box("red_block", {0.02, 0.02, 0.02}, {0.85f, 0.1f, 0.1f, 1}, 0.1), 2));
  t.objects.push_back(in_slot(box("cream_cheese", {0.035, 0.025, 0.018}, {0.85f, 0.9f, 1.0f, 1}, 0.08), 3));
  t.slots = {{-0.15, -0.15}, {-0.05, 0.0}, {0.06, 0.08}, {0.0, 0.21}, {0.05, -0.09}, {-0.17, -0.02}};
}

// Spatial-suite scene: two identical black bowls (bowl_a is the one to move), plate, ramekin, cookie box and
// a fixed wooden cabinet; `pos` gives each movable object's nominal place, `on_top` its support if any.
TaskDef spatial(int i, const std::string& name, const std::string& relation, std::map<std::string, XY> pos,
                const std::string& a_on = "") {
  TaskDef t = task("spatial", i, name, "pick up the black bowl " + relation + " and place it on the plate", 220);
  t.objects.push_back(wooden_cabinet());
  for (const char* n : {"plate", "ramekin", "cookie_box"}) {
    ObjectDef o = std::string(n) == "plate" ? plate() : std::string(n) == "ramekin" ? ramekin() : cookie_box();
    t.objects.push_back(at(o, pos.at(n), 0.015));
  }
  ObjectDef a = at(bowl("bowl_a"), a_on.empty() ? pos.at("bowl_a") : XY{0, 0}, 0.015);
  if (!a_on.empty()) a = on(a, a_on);
  t.objects.push_back(a);
  t.objects.push_back(at(bowl("bowl_b"), pos.at("bowl_b"), 0.015));
  t.goals = {place("bowl_a", "plate")};
  return t;
}

}  // namespace

std::vector<TaskDef> spatial_suite() {
  std::vector<TaskDef> s;
  s.push_back(spatial(0, "bowl_between_plate_and_ramekin", "between the plate and the ramekin",
                      {{"plate", {0.0, -0.15}}, {"ramekin", {0.0, 0.14}}, {"cookie_box", {-0.2, 0.1}},
                       {"bowl_a", {0.0, 0.0}}, {"bowl_b", {-0.2, -0.1}}}));
  s.push_back(spatial(1, "bowl_next_to_ramekin", "next to the ramekin",
                      {{"plate", {0.0, -0.12}}, {"ramekin", {-0.15, 0.12}}, {"cookie_box", {-0.22, -0.12}},
                       {"bowl_a", {-0.15, 0.04}}, {"bowl_b", {0.04, 0.08}}}));
  s.push_back(spatial(2, "bowl_table_center", "from the table center",
                      {{"plate", {0.03, -0.17}}, {"ramekin", {0.03, 0.15}}, {"cookie_box", {-0.22, -0.14}},
                       {"bowl_a", {-0.08, 0.0}}, {"bowl_b", {-0.2, 0.13}}}));
  s.push_back(spatial(3, "bowl_on_cookie_box", "on the cookie box",
                      {{"plate", {0.0, -0.12}}, {"ramekin", {-0.2, -0.1}}, {"cookie_box", {-0.14, 0.08}},
                       {"bowl_b", {0.03, 0.12}}},
                      "cookie_box"));
  s.push_back(spatial(4, "bowl_next_to_cookie_box", "next to the cookie box",
                      {{"plate", {0.02, 0.12}}, {"ramekin", {-0.2, 0.1}}, {"cookie_box", {-0.2, -0.12}},
                       {"bowl_a", {-0.08, -0.14}}, {"bowl_b", {0.04, -0.06}}}));
  s.push_back(spatial(5, "bowl_on_ramekin", "on the ramekin",
                      {{"plate", {0.0, 0.1}}, {"ramekin", {-0.12, -0.12}}, {"cookie_box", {0.04, -0.16}},
                       {"bowl_b", {-0.2, 0.1}}},
                      "ramekin"));
  s.push_back(spatial(6, "bowl_next_to_plate", "next to the plate",
                      {{"plate", {-0.02, 0.0}}, {"ramekin", {-0.22, 0.1}}, {"cookie_box", {0.04, -0.17}},
                       {"bowl_a", {-0.02, 0.12}}, {"bowl_b", {-0.2, -0.12}}}));
  s.push_back(spatial(7, "bowl_on_wooden_cabinet", "on the wooden cabinet",
                      {{"plate", {0.0, -0.05}}, {"ramekin", {0.03, 0.15}}, {"cookie_box", {-0.2, -0.04}},
                       {"bowl_b", {-0.1, -0.18}}},
                      "wooden_cabinet"));
  s.push_back(spatial(8, "bowl_in_front_of_cookie_box", "in front of the cookie box",
                      {{"plate", {0.02, 0.15}}, {"ramekin", {-0.22, -0.18}}, {"cookie_box", {-0.2, 0.0}},
                       {"bowl_a", {-0.08, 0.0}}, {"bowl_b", {-0.06, -0.16}}}));
  s.push_back(spatial(9, "bowl_behind_ramekin", "behind the ramekin",
                      {{"plate", {0.02, 0.12}}, {"ramekin", {-0.06, -0.1}}, {"cookie_box", {-0.18, 0.13}},
                       {"bowl_a", {-0.19, -0.1}}, {"bowl_b", {0.05, -0.1}}}));
  return s;
}

std::vector<TaskDef> object_suite(bool shuffled) {
  std::vector<TaskDef> s;
  auto items = groceries();
  for (int i = 0; i < 10; ++i) {
    TaskDef t = task("object", i, "pick_up_" + items[i].def.name,
                     "pick up the " + items[i].label + " and place it in the basket", 280);
    object_scene(t, {i}, shuffled);
    t.goals = {into(items[i].def.name, "basket")};
    s.push_back(t);
  }
  if (shuffled) rename_suite(s, "object_shuffled");
  return s;
}

std::vector<TaskDef> goal_suite() {
  struct G {
    std::string name, instr;
    std::vector<Goal> goals;
  };
  const std::vector<G> gs = {
      {"open_the_drawer", "open the drawer of the cabinet", {open_drawer("cabinet")}},
      {"press_the_button", "press the button", {press("button")}},
      {"bowl_on_plate", "put the bowl on the plate", {place("bowl", "plate")}},
      {"block_on_plate", "put the red block on the plate", {place("red_block", "plate")}},
      {"cream_cheese_on_plate", "put the cream cheese on the plate", {place("cream_cheese", "plate")}},
      {"stack_block_on_cream_cheese", "stack the red block on the cream cheese", {place("red_block", "cream_cheese")}},
      {"bowl_on_cabinet", "put the bowl on top of the cabinet", {place("bowl", "cabinet")}},
      {"block_on_cabinet", "put the red block on top of the cabinet", {place("red_block", "cabinet")}},
      {"push_plate_to_front", "push the plate to the front of the table", {push_front("plate", 0.1)}},
      {"cream_cheese_on_cabinet", "put the cream cheese on top of the cabinet", {place("cream_cheese", "cabinet")}},
  };
  std::vector<TaskDef> s;
  for (size_t i = 0; i < gs.size(); ++i) {
    TaskDef t = task("goal", static_cast<int>(i), gs[i].name, gs[i].instr, 300);
    goal_scene(t);
    if (gs[i].goals[0].kind == Goal::kPushedForward) {
      // The plate needs a clear lane behind it (for the fingers) and in front of it (to slide into).
      for (auto& o : t.objects)
        if (o.name == "plate") o = at(plate(), {-0.07, 0.0}, 0.02);
      t.slots = {{-0.15, -0.15}, {0.07, -0.12}, {0.08, 0.13}, {-0.05, 0.17}};
    }
    t.goals = gs[i].goals;
    s.push_back(t);
  }
  return s;
}

std::vector<TaskDef> long_suite(bool shuffled) {
  std::vector<TaskDef> s;
  auto add_goal = [&](const std::string& name, const std::string& instr, std::vector<Goal> goals) {
    TaskDef t = task("long", static_cast<int>(s.size()), name, instr, 520);
    goal_scene(t);
    t.goals = goals;
    s.push_back(t);
  };
  auto add_object = [&](const std::string& name, const std::string& instr, int a, int b) {
    TaskDef t = task("long", static_cast<int>(s.size()), name, instr, 520);
    object_scene(t, {a, b}, shuffled);
    auto items = groceries();
    t.goals = {into(items[a].def.name, "basket", {0, -0.035}), into(items[b].def.name, "basket", {0, 0.035})};
    s.push_back(t);
  };
  add_object("soup_and_sauce_in_basket", "put both the alphabet soup and the tomato sauce in the basket", 0, 5);
  add_object("cheese_and_butter_in_basket", "put both the cream cheese and the butter in the basket", 1, 6);
  add_goal("bowl_on_plate_and_press_button", "put the bowl on the plate and press the button",
           {place("bowl", "plate"), press("button")});
  add_goal("open_drawer_and_bowl_on_cabinet", "open the drawer and put the bowl on top of the cabinet",
           {open_drawer("cabinet"), place("bowl", "cabinet")});
  add_goal("stack_block_and_press_button", "stack the red block on the cream cheese and press the button",
           {place("red_block", "cream_cheese"), press("button")});
  add_goal("bowl_and_block_on_plate", "put both the bowl and the red block on the plate",
           {place("bowl", "plate", {0, 0.026}), place("red_block", "plate", {0, -0.03})});
  add_goal("open_drawer_and_press_button", "open the drawer and press the button",
           {open_drawer("cabinet"), press("button")});
  add_goal("cheese_on_plate_and_bowl_on_cabinet", "put the cream cheese on the plate and the bowl on top of the cabinet",
           {place("cream_cheese", "plate"), place("bowl", "cabinet")});
  add_object("ketchup_and_milk_in_basket", "put both the ketchup and the milk in the basket", 4, 7);
  add_goal("block_on_cabinet_and_press_button", "put the red block on top of the cabinet and press the button",
           {place("red_block", "cabinet"), press("button")});
  if (shuffled) rename_suite(s, "long_shuffled");
  return s;
}

// Instruction probes: two tasks on one layout (the same seed, so initial state k of both is the same scene),
// told apart by the instruction only. Task 0 is `base`, task 1 the same scene with another instruction and goal.
namespace {
std::vector<TaskDef> probe_pair(const std::string& suite, const TaskDef& base, const std::string& name,
                                const std::string& instruction, const Goal& goal) {
  std::vector<TaskDef> s = {base, base};
  s[1].name = name;
  s[1].instruction = instruction;
  s[1].goals = {goal};
  const auto seed = task(suite, 0, "", "", 0).seed;
  for (TaskDef& t : s) {
    t.suite = suite;
    t.seed = seed;
  }
  return s;
}
}  // namespace

std::vector<TaskDef> spatial_pair_suite() {
  return probe_pair("spatial_pair", spatial_suite()[0], "bowl_behind_plate",
                    "pick up the black bowl behind the plate and place it on the plate",  // bowl_b at (-0.2, -0.1)
                    place("bowl_b", "plate"));
}

std::vector<TaskDef> object_pair_suite(bool shuffled) {  // soup, bbq sauce, tomato sauce, milk, juice
  auto s = probe_pair("object_pair", object_suite(shuffled)[0], "pick_up_tomato_sauce",
                      "pick up the tomato sauce and place it in the basket", into("tomato_sauce", "basket"));
  if (shuffled) rename_suite(s, "object_pair_shuffled");
  return s;
}

}  // namespace rynn::sim
