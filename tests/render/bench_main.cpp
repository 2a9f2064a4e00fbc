// Prints the render benchmark as JSON: isim_render_bench [--plain] [FRAMES] [BACKEND...]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "isim/render/bench.hpp"

int main(int argc, char** argv) {
  isim::render::RenderBenchmarkOptions opt;
  int i = 1;
  if (i < argc && std::strcmp(argv[i], "--plain") == 0) {
    opt.plain_ground = true;
    ++i;
  }
  if (i < argc) opt.frames = std::atoi(argv[i++]);
  for (; i < argc; ++i) opt.backends.emplace_back(argv[i]);
  try {
    const isim::render::RenderBenchmarkResult r = isim::render::RunRenderBenchmark(opt);
    std::printf("{\n  \"lp_num_threads\": \"%s\",\n  \"ground\": \"%s\",\n", r.lp_num_threads.c_str(),
                opt.plain_ground ? "plain" : "field");
    for (const auto& b : r.backends)
      std::printf("  \"renderer_%s\": \"%s\",\n", b.backend.c_str(), b.description.c_str());
    const auto figures = isim::render::BenchmarkFigures(r);
    for (std::size_t k = 0; k < figures.size(); ++k)
      std::printf("  \"%s\": %.1f%s\n", figures[k].first.c_str(), figures[k].second,
                  k + 1 < figures.size() ? "," : "");
    std::printf("}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
