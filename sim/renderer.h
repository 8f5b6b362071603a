#pragma once
// Headless OpenGL rendering of a MuJoCo model through OSMesa (software, no display needed).
// Each Renderer owns one OSMesa context and one mjrContext for one model; render() makes it current,
// so several renderers can live in one thread. Images come back (H,W,3) RGB, top row first (upright).
#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rynn::sim {

class Renderer {
 public:
  // width/height must not exceed the model's <visual><global offwidth offheight>.
  Renderer(const mjModel* m, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders fixed camera `camera` (id) of the current state of d into out (H*W*3 bytes, top row first).
  void render(const mjModel* m, mjData* d, int camera, uint8_t* out);
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  void make_current();
  int w_, h_;
  void* osmesa_ = nullptr;           // OSMesaContext
  std::vector<uint8_t> color_;       // OSMesa's default framebuffer (RGBA); MuJoCo renders to its own FBO
  std::vector<uint8_t> rows_;        // bottom-up read-back buffer
  mjrContext con_;
  mjvScene scn_;
  mjvOption opt_;
  mjvCamera cam_;
};

}  // namespace rynn::sim
