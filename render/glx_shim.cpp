// GLX stand-ins so that Debian's VTK 9.1 (built for X only) renders on an OSMesa context.
//
// Why: VTK initialises OpenGL with the system GLEW 2.2. glewInit() loads entry points through
// glXGetProcAddressARB (glvnd's libGLX, which knows nothing of OSMesa and returns dispatch stubs
// with no context behind them) and then glxewInit() insists on a current GLX display, calls
// glXQueryVersion and glXGetClientString on it, which crash in libX11 without an X server.
// Defining these symbols in the executable (exported, so they win symbol lookup over libGLX;
// see render/CMakeLists.txt) redirects GLEW to OSMesa:
//  - glXGetProcAddressARB / glXGetProcAddress forward to OSMesaGetProcAddress, except that
//    "glXGetCurrentDisplay" yields a stand-in returning a dummy non-null Display*;
//  - glXQueryVersion reports GLX 1.4 and glXGetClientString returns "" (no GLX extensions).
// Nothing here ever talks to X; the dummy display is only compared against null and passed
// back to these stand-ins. This file must be linked as an object into every rendering program.
#include "render/glx_shim.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstring>

namespace {

using GlProc = void (*)();

// Opaque stand-in for an X Display; never dereferenced.
struct FakeDisplay {
  char unused[64];
};
FakeDisplay fake_display;

void* fakeGetCurrentDisplay() {
  return &fake_display;
}

GlProc forwardProcAddress(const unsigned char* name) {
  const char* n = reinterpret_cast<const char*>(name);
  if (n == nullptr) return nullptr;
  if (std::strcmp(n, "glXGetCurrentDisplay") == 0) {
    return reinterpret_cast<GlProc>(&fakeGetCurrentDisplay);
  }
  // Other glX* entry points have no OSMesa equivalent; GLEW treats null as "not supported".
  return reinterpret_cast<GlProc>(OSMesaGetProcAddress(n));
}

}  // namespace

// Signatures match <GL/glx.h> at the ABI level (Display* -> void*, Bool -> int) without pulling
// in X11 headers.
extern "C" {

__attribute__((visibility("default"))) GlProc glXGetProcAddressARB(const unsigned char* name) {
  return forwardProcAddress(name);
}

__attribute__((visibility("default"))) GlProc glXGetProcAddress(const unsigned char* name) {
  return forwardProcAddress(name);
}

__attribute__((visibility("default"))) int glXQueryVersion(void* /*display*/, int* major,
                                                           int* minor) {
  if (major != nullptr) *major = 1;
  if (minor != nullptr) *minor = 4;
  return 1;  // True
}

__attribute__((visibility("default"))) const char* glXGetClientString(void* /*display*/,
                                                                      int /*name*/) {
  return "";
}

}  // extern "C"

namespace undex::render {

bool glxShimActive() {
  // Ask the dynamic linker which definitions the process resolves to: ours only if exported from
  // the executable (or loaded ahead of libGLX).
  void* proc = dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  void* version = dlsym(RTLD_DEFAULT, "glXQueryVersion");
  void* client = dlsym(RTLD_DEFAULT, "glXGetClientString");
  return proc == reinterpret_cast<void*>(&glXGetProcAddressARB) &&
         version == reinterpret_cast<void*>(&glXQueryVersion) &&
         client == reinterpret_cast<void*>(&glXGetClientString);
}

}  // namespace undex::render
