#include "osmesa_api.hpp"

#include <dlfcn.h>

#include <atomic>
#include <mutex>

namespace trajsim::sim::gl {
namespace {

struct Loaded {
  Api api{};
  std::string error;
  bool ok = false;
};

// the runtime library (libosmesa6), then the development symlink
constexpr const char* kLibraries[] = {"libOSMesa.so.8", "libOSMesa.so"};

template <class F>
bool resolve(void* lib, const char* name, F& out, std::string& error) {
  void* p = dlsym(lib, name);
  if (p == nullptr) {
    error = std::string("renderer: ") + name + " not found in libOSMesa";
    return false;
  }
  out = reinterpret_cast<F>(p);
  return true;
}

Loaded load() {
  Loaded l;
  void* lib = nullptr;
  for (const char* name : kLibraries) {
    // RTLD_GLOBAL: MuJoCo's loader looks the GL functions up in the same library
    lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL);
    if (lib != nullptr) break;
  }
  if (lib == nullptr) {
    l.error = "renderer: cannot load libOSMesa.so.8 (Mesa's off-screen OpenGL; Debian: apt-get install libosmesa6)";
    return l;
  }
  Api& a = l.api;
  std::string& e = l.error;
  l.ok = resolve(lib, "OSMesaCreateContextExt", a.CreateContextExt, e) &&
         resolve(lib, "OSMesaMakeCurrent", a.MakeCurrent, e) &&
         resolve(lib, "OSMesaDestroyContext", a.DestroyContext, e) &&
         resolve(lib, "OSMesaGetCurrentContext", a.GetCurrentContext, e) &&
         resolve(lib, "glPushAttrib", a.PushAttrib, e) && resolve(lib, "glPopAttrib", a.PopAttrib, e) &&
         resolve(lib, "glMatrixMode", a.MatrixMode, e) && resolve(lib, "glPushMatrix", a.PushMatrix, e) &&
         resolve(lib, "glPopMatrix", a.PopMatrix, e) && resolve(lib, "glLoadIdentity", a.LoadIdentity, e) &&
         resolve(lib, "glViewport", a.Viewport, e) && resolve(lib, "glDepthRange", a.DepthRange, e) &&
         resolve(lib, "glEnable", a.Enable, e) && resolve(lib, "glDisable", a.Disable, e) &&
         resolve(lib, "glDepthFunc", a.DepthFunc, e) && resolve(lib, "glDepthMask", a.DepthMask, e) &&
         resolve(lib, "glShadeModel", a.ShadeModel, e) && resolve(lib, "glBegin", a.Begin, e) &&
         resolve(lib, "glEnd", a.End, e) && resolve(lib, "glColor3f", a.Color3f, e) &&
         resolve(lib, "glVertex3f", a.Vertex3f, e);
  return l;
}

std::atomic<bool> g_requested{false};

}  // namespace

bool requested() { return g_requested.load(); }

const Api* api(std::string& error) {
  g_requested.store(true);
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  if (!loaded.ok) {
    error = loaded.error;
    return nullptr;
  }
  return &loaded.api;
}

}  // namespace trajsim::sim::gl
