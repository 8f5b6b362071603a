#include "sim/renderer.h"

#include <GL/osmesa.h>

#include <cstring>

#include "core/check.h"
#include "sim/mujoco_util.h"

namespace rynn::sim {

Renderer::Renderer(const mjModel* m, int width, int height) : w_(width), h_(height) {
  install_mujoco_handlers();
  if (width <= 0 || height <= 0) throw_error("renderer: bad image size ", width, "x", height);
  if (width > m->vis.global.offwidth || height > m->vis.global.offheight)
    throw_error("renderer: image ", width, "x", height, " exceeds the scene's offscreen buffer ",
                m->vis.global.offwidth, "x", m->vis.global.offheight);
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx) throw_error("renderer: OSMesaCreateContextExt failed (is libosmesa6 installed?)");
  osmesa_ = ctx;
  color_.assign(static_cast<size_t>(w_) * h_ * 4, 0);
  make_current();
  mjv_defaultScene(&scn_);
  mjv_defaultOption(&opt_);
  mjv_defaultCamera(&cam_);
  mjr_defaultContext(&con_);
  try {
    mjv_makeScene(m, &scn_, 2000);
    mjr_makeContext(m, &con_, mjFONTSCALE_100);
  } catch (...) {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(ctx);
    throw;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) throw_error("renderer: offscreen framebuffer not supported");
  // Cheap, deterministic look: no shadows, reflections or skybox (they cost most of a software frame).
  scn_.flags[mjRND_SHADOW] = 0;
  scn_.flags[mjRND_REFLECTION] = 0;
  scn_.flags[mjRND_SKYBOX] = 0;
  cam_.type = mjCAMERA_FIXED;
  rows_.resize(static_cast<size_t>(w_) * h_ * 3);
}

Renderer::~Renderer() {
  make_current();
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  OSMesaDestroyContext(static_cast<OSMesaContext>(osmesa_));
}

void Renderer::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(osmesa_), color_.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw_error("renderer: OSMesaMakeCurrent failed");
}

void Renderer::render(const mjModel* m, mjData* d, int camera, uint8_t* out) {
  RYNN_CHECK(camera >= 0 && camera < m->ncam) << "camera id " << camera << " of " << m->ncam;
  make_current();
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  cam_.fixedcamid = camera;
  mjv_updateScene(m, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  scn_.flags[mjRND_SHADOW] = 0;
  scn_.flags[mjRND_REFLECTION] = 0;
  scn_.flags[mjRND_SKYBOX] = 0;
  mjrRect vp = {0, 0, w_, h_};
  mjr_render(vp, &scn_, &con_);
  mjr_readPixels(rows_.data(), nullptr, vp, &con_);
  // OpenGL rows are bottom-up: flip to top row first.
  const size_t row = static_cast<size_t>(w_) * 3;
  for (int y = 0; y < h_; ++y) std::memcpy(out + y * row, rows_.data() + (h_ - 1 - y) * row, row);
}

}  // namespace rynn::sim
