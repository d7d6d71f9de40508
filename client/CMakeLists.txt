# Pictures of hallucinated samples (Cairo): used by `mirage render`.
mirage_library(render
  SOURCES
    render/scene_renderer.cc
  DEPS mirage::hallucination PkgConfig::CAIRO)
