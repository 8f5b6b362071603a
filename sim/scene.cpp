#include "sim/scene.h"

#include "core/check.h"
#include "sim/mjcf.h"
#include "sim/panda.h"
#include "sim/so100.h"

namespace rynn::sim {

using mjcf::num;
using mjcf::rgba;
using mjcf::vec;

namespace {

std::string geom_box(const std::string& name, const mjcf::Vec3& pos, const mjcf::Vec3& half,
                     const std::array<float, 4>& color, const std::string& extra = "") {
  return "<geom name=\"" + name + "\" type=\"box\" pos=\"" + vec(pos) + "\" size=\"" + vec(half) + "\" rgba=\"" +
         rgba(color) + "\" " + extra + "/>";
}

std::string object_xml(const ObjectDef& o) {
  const double hh = half_height(o);
  const double x = o.xy[0], y = o.xy[1], z = kTableZ + hh;
  const std::string mass = "mass=\"" + num(o.movable ? o.mass : 1.0) + "\"";
  std::string s = "<body name=\"" + o.name + "\" pos=\"" + vec(x, y, z) + "\">";
  if (o.movable) s += "<freejoint name=\"" + o.name + "_joint\"/>";
  switch (o.shape) {
    case Shape::kBox:
      s += geom_box(o.name + "_g", {0, 0, 0}, {o.size[0], o.size[1], o.size[2]}, o.rgba, mass);
      break;
    case Shape::kCylinder: {
      // MuJoCo 2.2 collides cylinders through its general convex solver with a single contact point, which
      // makes flat things wobble and slide; collide as an octagonal prism (two boxes, hidden group 3) instead.
      s += "<geom name=\"" + o.name + "_g\" type=\"cylinder\" size=\"" + num(o.size[0]) + " " + num(o.size[1]) +
           "\" rgba=\"" + rgba(o.rgba) + "\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>";
      const double a = 0.86 * o.size[0];
      const std::string half = "mass=\"" + num((o.movable ? o.mass : 1.0) / 2) + "\" group=\"3\"";
      s += geom_box(o.name + "_c0", {0, 0, 0}, {a, a, o.size[1]}, o.rgba, half);
      s += geom_box(o.name + "_c1", {0, 0, 0}, {a, a, o.size[1]}, o.rgba, half + " quat=\"0.9238795 0 0 0.3826834\"");
      break;
    }
    case Shape::kBasket: {
      // Origin at the centre of the basket's bottom; floor 1 cm thick, walls 0.6 cm.
      const double ix = o.size[0], iy = o.size[1], wh = o.size[2], t = 0.006, f = 0.01;
      const std::string m = "mass=\"" + num(o.mass / 5) + "\"";
      s += geom_box(o.name + "_floor", {0, 0, f / 2}, {ix + t, iy + t, f / 2}, o.rgba, m);
      s += geom_box(o.name + "_w0", {ix + t / 2, 0, wh / 2}, {t / 2, iy + t, wh / 2}, o.rgba, m);
      s += geom_box(o.name + "_w1", {-ix - t / 2, 0, wh / 2}, {t / 2, iy + t, wh / 2}, o.rgba, m);
      s += geom_box(o.name + "_w2", {0, iy + t / 2, wh / 2}, {ix, t / 2, wh / 2}, o.rgba, m);
      s += geom_box(o.name + "_w3", {0, -iy - t / 2, wh / 2}, {ix, t / 2, wh / 2}, o.rgba, m);
      break;
    }
    case Shape::kCabinet: {
      // Origin at the cabinet's centre. Open towards -y, where a drawer slides out; the drawer's handle is a
      // vertical plate in front of it that a top-down gripper can clamp.
      const double hx = o.size[0], hy = o.size[1], hz = o.size[2], t = 0.01;
      const std::array<float, 4> dark = {o.rgba[0] * 0.7f, o.rgba[1] * 0.7f, o.rgba[2] * 0.7f, 1.0f};
      s += geom_box(o.name + "_top", {0, 0, hz - t / 2}, {hx, hy, t / 2}, o.rgba);
      s += geom_box(o.name + "_back", {0, hy - t / 2, 0}, {hx, t / 2, hz}, o.rgba);
      s += geom_box(o.name + "_side0", {hx - t / 2, 0, 0}, {t / 2, hy, hz}, o.rgba);
      s += geom_box(o.name + "_side1", {-hx + t / 2, 0, 0}, {t / 2, hy, hz}, o.rgba);
      s += "<site name=\"" + o.name + "_topsite\" pos=\"0 0 " + num(hz) + "\" size=\"0.005\" rgba=\"0 0 0 0\"/>";
      const double dx = hx - t - 0.002, dy = hy - t / 2 - 0.002, dz = hz - t - 0.004;
      s += "<body name=\"" + o.name + "_drawer\" pos=\"0 " + num(-t / 2) + " " + num(-t / 2 + 0.002) + "\">";
      s += "<joint name=\"" + o.name + "_slide\" type=\"slide\" axis=\"0 -1 0\" range=\"0 " + num(hy * 1.2) +
           "\" damping=\"8\" armature=\"0.05\"/>";
      s += geom_box(o.name + "_drawer_g", {0, 0, 0}, {dx, dy, dz}, dark, "mass=\"0.3\"");
      const double hy0 = -dy - 0.05;  // handle plate stands 5 cm off the front
      s += geom_box(o.name + "_handle", {0, hy0, 0.01}, {0.035, 0.005, 0.018}, {0.2f, 0.2f, 0.2f, 1.0f},
                    "mass=\"0.02\"");
      s += geom_box(o.name + "_handle_arm", {0, (hy0 - dy) / 2, 0.01}, {0.008, -(dy + hy0) / 2, 0.006},
                    {0.2f, 0.2f, 0.2f, 1.0f}, "mass=\"0.01\" contype=\"0\" conaffinity=\"0\"");
      s += "<site name=\"" + o.name + "_handlesite\" pos=\"0 " + num(hy0) + " 0.01\" size=\"0.005\" rgba=\"0 0 0 0\"/>";
      s += "</body>";
      break;
    }
    case Shape::kButton: {
      const double r = o.size[0], hb = o.size[1];
      s += "<geom name=\"" + o.name + "_base\" type=\"cylinder\" size=\"" + num(r) + " " + num(hb) +
           "\" rgba=\"0.3 0.3 0.3 1\" contype=\"2\" conaffinity=\"2\"/>";
      s += "<body name=\"" + o.name + "_cap\" pos=\"0 0 " + num(hb + 0.012) + "\">";
      s += "<joint name=\"" + o.name + "_press\" type=\"slide\" axis=\"0 0 1\" range=\"-0.014 0\" stiffness=\"150\" "
           "springref=\"0\" damping=\"3\"/>";
      s += "<geom name=\"" + o.name + "_cap_g\" type=\"cylinder\" size=\"" + num(r * 0.6) + " 0.012\" rgba=\"" +
           rgba(o.rgba) + "\" mass=\"0.02\" contype=\"1\" conaffinity=\"1\"/>";
      s += "</body>";
      break;
    }
  }
  s += "</body>\n";
  return s;
}

}  // namespace

std::string scene_xml(const TaskDef& task, int res) {
  RYNN_CHECK(res > 0) << "res " << res;
  std::string s;
  s += "<mujoco model=\"rynn_" + task.suite + "_" + task.name + "\">\n";
  s += "<compiler angle=\"radian\" autolimits=\"true\"/>\n";
  s += "<option timestep=\"0.002\" cone=\"elliptic\" impratio=\"10\"/>\n";
  s += "<size nconmax=\"400\" njmax=\"1600\"/>\n";
  s += "<visual><global offwidth=\"" + std::to_string(res) + "\" offheight=\"" + std::to_string(res) +
       "\"/><quality shadowsize=\"0\"/><map znear=\"0.01\"/><headlight ambient=\"0.35 0.35 0.35\" "
       "diffuse=\"0.5 0.5 0.5\"/></visual>\n";
  s += "<default><geom condim=\"4\" friction=\"1 0.01 0.0001\" solref=\"0.01 1\" contype=\"3\" conaffinity=\"3\"/>"
       "<default class=\"panda_vis\"><geom contype=\"0\" conaffinity=\"0\" group=\"1\"/></default>"
       "<default class=\"panda_col\"><geom contype=\"3\" conaffinity=\"3\"/></default></default>\n";
  s += "<worldbody>\n";
  s += "<light directional=\"true\" pos=\"0.5 0.3 3\" dir=\"-0.3 -0.2 -1\" diffuse=\"0.5 0.5 0.5\" "
       "castshadow=\"false\"/>\n";
  s += "<geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" rgba=\"0.35 0.35 0.4 1\" contype=\"0\" "
       "conaffinity=\"0\"/>\n";
  s += "<geom name=\"wall\" type=\"box\" pos=\"-1.2 0 1.2\" size=\"0.02 3 1.2\" rgba=\"0.75 0.78 0.8 1\" "
       "contype=\"0\" conaffinity=\"0\"/>\n";
  s += "<geom name=\"table\" type=\"box\" pos=\"0 0 " + num(kTableZ - 0.025) +
       "\" size=\"0.45 0.6 0.025\" rgba=\"0.62 0.45 0.3 1\"/>\n";
  for (double lx : {-0.4, 0.4})
    for (double ly : {-0.55, 0.55})
      s += "<geom type=\"box\" pos=\"" + vec(lx, ly, (kTableZ - 0.05) / 2) + "\" size=\"0.03 0.03 " +
           num((kTableZ - 0.05) / 2) + "\" rgba=\"0.5 0.36 0.24 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  // Front camera: in front of the table looking back at the robot (image right = world +y).
  const mjcf::Vec3 cam = {0.75, 0.0, 1.4}, target = {-0.12, 0.0, kTableZ};
  s += "<camera name=\"agentview\" pos=\"" + vec(cam) + "\" xyaxes=\"" + mjcf::look_at(cam, target) +
       "\" fovy=\"45\"/>\n";
  if (task.robot == Robot::kPanda)
    s += panda::body_xml({-0.56, 0.0, kTableZ});
  else
    s += so100::body_xml({kSo100BaseX, 0.0, kTableZ});
  for (const auto& o : task.objects) s += object_xml(o);
  s += "</worldbody>\n<actuator>\n";
  s += task.robot == Robot::kPanda ? panda::actuator_xml() : so100::actuator_xml();
  s += "</actuator>\n<contact>\n";
  s += task.robot == Robot::kPanda ? panda::contact_xml() : so100::contact_xml();
  for (const auto& o : task.objects)
    if (o.shape == Shape::kCabinet) s += "<exclude body1=\"" + o.name + "\" body2=\"" + o.name + "_drawer\"/>\n";
  s += "</contact>\n";
  if (task.robot == Robot::kSo100) s += "<equality>\n" + so100::equality_xml() + "</equality>\n";
  s += "</mujoco>\n";
  return s;
}

}  // namespace rynn::sim
