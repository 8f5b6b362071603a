#include "sim/mujoco_util.h"

#include <cstdio>
#include <cstring>
#include <mutex>

#include "core/check.h"

namespace rynn::sim {

namespace {
void throw_on_error(const char* msg) { throw_error("mujoco: ", msg); }
void print_warning(const char* msg) { std::fprintf(stderr, "warning: mujoco: %s\n", msg); }

int lookup(const mjModel* m, mjtObj type, const std::string& name, const char* what) {
  int id = mj_name2id(m, type, name.c_str());
  RYNN_CHECK(id >= 0) << "no " << what << " named '" << name << "' in the scene";
  return id;
}
}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_on_error;
    mju_user_warning = print_warning;
  });
}

ModelPtr load_model_xml(const std::string& xml, const std::string& what) {
  install_mujoco_handlers();
  // mjVFS is large (thousands of file slots): keep it on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* fname = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(xml.size())) != 0)
    throw_error(what, ": cannot create MuJoCo virtual file");
  int idx = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(fname, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!m) throw_error(what, ": MuJoCo could not compile the scene: ", err);
  return ModelPtr(m);
}

int body_id(const mjModel* m, const std::string& n) { return lookup(m, mjOBJ_BODY, n, "body"); }
int site_id(const mjModel* m, const std::string& n) { return lookup(m, mjOBJ_SITE, n, "site"); }
int joint_id(const mjModel* m, const std::string& n) { return lookup(m, mjOBJ_JOINT, n, "joint"); }
int camera_id(const mjModel* m, const std::string& n) { return lookup(m, mjOBJ_CAMERA, n, "camera"); }
int actuator_id(const mjModel* m, const std::string& n) { return lookup(m, mjOBJ_ACTUATOR, n, "actuator"); }

}  // namespace rynn::sim
