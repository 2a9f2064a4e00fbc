// Per-thread reuse of renderers for the camera in the loop (private to flight/; campaign/ opens a scope per worker thread). Creating a
// renderer (GL context, framebuffer, shader compilation on llvmpipe) costs ~0.2 s, more than
// flying a run; the runs a campaign worker flies one after another share one. The renderer
// draws each frame from its full state, so a reused one renders exactly what a new one would
// (test Batch.RenderedRunsDoNotDependOnRendererReuse).
#pragma once

#include <memory>

#include "isim/render/renderer.hpp"

namespace isim::flight {

// While one is alive on a thread, CameraRenderer() on that thread reuses renderers (at most a
// few configurations, the least recently used dropped); they are destroyed with the scope, so
// no GL context outlives the worker (none is left to process-exit teardown).
class RendererCacheScope {
 public:
  RendererCacheScope();
  ~RendererCacheScope();
  RendererCacheScope(const RendererCacheScope&) = delete;
  RendererCacheScope& operator=(const RendererCacheScope&) = delete;
};

// A renderer for (config, camera, scene): from this thread's cache inside a RendererCacheScope,
// else a new one. Use it on this thread only.
std::unique_ptr<render::Renderer> CameraRenderer(const render::RenderConfig& config,
                                                 const render::CameraConfig& camera,
                                                 const render::SceneConfig& scene);

}  // namespace isim::flight
