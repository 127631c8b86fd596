// An OSMesa (llvmpipe) GL 3.3 core context rendering into client memory,
// for headless mode. Kept apart from gl/gl.h: osmesa.h brings the system
// GL prototypes, which would clash with our loaded entry points.
#pragma once

#include <string>
#include <vector>

namespace mofa {

class OsMesaContext {
 public:
  OsMesaContext() = default;
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  ~OsMesaContext();

  bool create(int width, int height, std::string* error);
  static void* get_proc(const char* name);

 private:
  void* context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace mofa
