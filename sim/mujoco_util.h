#pragma once
// Small helpers around the MuJoCo 2.2 C API: error handlers that throw, loading a model from an XML string,
// and owning pointers for mjModel / mjData.
#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace rynn::sim {

// Replaces MuJoCo's error handler (which exits the process) by one that throws rynn::Error, and its warning
// handler by one that prints "warning: mujoco: ..." to stderr. Idempotent, thread-safe.
void install_mujoco_handlers();

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Compiles an MJCF document held in memory (through MuJoCo's virtual file system).
// `what` names the scene in error messages. Throws rynn::Error with MuJoCo's message on failure.
ModelPtr load_model_xml(const std::string& xml, const std::string& what);

// Name -> id lookups that throw rynn::InternalError for a missing name (scene and code out of sync).
int body_id(const mjModel* m, const std::string& name);
int site_id(const mjModel* m, const std::string& name);
int joint_id(const mjModel* m, const std::string& name);
int camera_id(const mjModel* m, const std::string& name);
int actuator_id(const mjModel* m, const std::string& name);

}  // namespace rynn::sim
