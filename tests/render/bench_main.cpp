// Prints the render benchmark as JSON: isim_render_bench [FRAMES] [BACKEND...]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "isim/render/bench.hpp"

int main(int argc, char** argv) {
  isim::render::RenderBenchmarkOptions opt;
  if (argc > 1) opt.frames = std::atoi(argv[1]);
  for (int i = 2; i < argc; ++i) opt.backends.emplace_back(argv[i]);
  try {
    const isim::render::RenderBenchmarkResult r = isim::render::RunRenderBenchmark(opt);
    std::printf("{\n  \"lp_num_threads\": \"%s\",\n", r.lp_num_threads.c_str());
    for (const auto& b : r.backends)
      std::printf("  \"renderer_%s\": \"%s\",\n", b.backend.c_str(), b.description.c_str());
    const auto figures = isim::render::BenchmarkFigures(r);
    for (std::size_t i = 0; i < figures.size(); ++i)
      std::printf("  \"%s\": %.1f%s\n", figures[i].first.c_str(), figures[i].second,
                  i + 1 < figures.size() ? "," : "");
    std::printf("}\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
