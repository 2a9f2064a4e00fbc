#include "isim/flight/renderer_cache.hpp"

#include <list>
#include <string>
#include <utility>

#include "isim/base/yaml_archive.hpp"

namespace isim::flight {

namespace {

constexpr std::size_t kMaxCached = 3;

using Cache = std::list<std::pair<std::string, std::shared_ptr<render::Renderer>>>;  // most recent first

thread_local Cache* t_cache = nullptr;

// Forwards to a cached renderer and keeps it alive while in use.
class Shared final : public render::Renderer {
 public:
  explicit Shared(std::shared_ptr<render::Renderer> r) : r_(std::move(r)) {}
  void Render(const render::SceneState& state, const render::CameraPose& pose, cv::Mat* bgr) override {
    r_->Render(state, pose, bgr);
  }
  void RenderBgra(const render::SceneState& state, const render::CameraPose& pose,
                  cv::Mat* bgra) override {
    r_->RenderBgra(state, pose, bgra);
  }
  std::string backend() const override { return r_->backend(); }
  std::string description() const override { return r_->description(); }

 private:
  std::shared_ptr<render::Renderer> r_;
};

}  // namespace

RendererCacheScope::RendererCacheScope() {
  if (!t_cache) t_cache = new Cache;
}

RendererCacheScope::~RendererCacheScope() {
  delete t_cache;
  t_cache = nullptr;
}

std::unique_ptr<render::Renderer> CameraRenderer(const render::RenderConfig& config,
                                                 const render::CameraConfig& camera,
                                                 const render::SceneConfig& scene) {
  if (!t_cache) return render::CreateRenderer(config, camera, scene);
  Cache& cache = *t_cache;
  const std::string key = ToYamlString(config) + "\n" + ToYamlString(camera) + "\n" + ToYamlString(scene);
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if (it->first == key) {
      cache.splice(cache.begin(), cache, it);
      return std::make_unique<Shared>(cache.front().second);
    }
  cache.emplace_front(key, std::shared_ptr<render::Renderer>(render::CreateRenderer(config, camera, scene)));
  if (cache.size() > kMaxCached) cache.pop_back();
  return std::make_unique<Shared>(cache.front().second);
}

}  // namespace isim::flight
