// OSMesa loaded at run time: a process maps libOSMesa (and, through it, LLVM) only once the
// first renderer asks for it, and the trajsim executable does not link it at all (#18: the
// start-up of every command paid ~67 M instructions for it).
#include "osmesa_api.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace trajsim::sim::gl {
namespace {

bool mapped(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  std::stringstream all;
  all << maps.rdbuf();
  return all.str().find(library) != std::string::npos;
}

// (first in this binary: nothing has loaded the library yet)
TEST(OsmesaApiTest, NothingIsMappedUntilTheFirstRendererAsks) {
  EXPECT_FALSE(mapped("libOSMesa")) << "linked or loaded before any renderer asked for it";
  EXPECT_FALSE(mapped("libLLVM"));
  std::string error;
  const Api* a = api(error);
  ASSERT_NE(a, nullptr) << error;
  EXPECT_TRUE(mapped("libOSMesa"));
  // every function resolved, and the same table for every later caller
  for (const void* f :
       {reinterpret_cast<const void*>(a->CreateContextExt), reinterpret_cast<const void*>(a->MakeCurrent),
        reinterpret_cast<const void*>(a->DestroyContext), reinterpret_cast<const void*>(a->GetCurrentContext),
        reinterpret_cast<const void*>(a->PushAttrib), reinterpret_cast<const void*>(a->Vertex3f)}) {
    EXPECT_NE(f, nullptr);
  }
  EXPECT_EQ(api(error), a);
}

TEST(OsmesaApiTest, TheLoadedLibraryMakesAContext) {
  std::string error;
  const Api* a = api(error);
  ASSERT_NE(a, nullptr) << error;
  OSMesaContext c = a->CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  ASSERT_NE(c, nullptr);
  std::vector<unsigned char> buffer(4 * 8 * 8);
  EXPECT_TRUE(a->MakeCurrent(c, buffer.data(), GL_UNSIGNED_BYTE, 8, 8));
  EXPECT_EQ(a->GetCurrentContext(), c);
  a->DestroyContext(c);
}

std::string ldd(const std::string& executable) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(("ldd " + executable + " 2>&1").c_str(), "r"), pclose);
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p.get())) out += buf;
  return out;
}

TEST(OsmesaApiTest, TheExecutablesDoNotLinkOsmesaOrLlvm) {
  // ldd lists what the loader maps at start-up. trajsim (plan, ik, --version) links none of
  // the simulation's libraries; trajsim-sim (every other command) links them, but not OSMesa
  const std::string front = ldd(TRAJSIM_BIN), sim = ldd(TRAJSIM_SIM_BIN);
  EXPECT_NE(front.find("libstdc++"), std::string::npos) << front;  // ldd ran and listed the libraries
  for (const char* lib : {"libOSMesa", "libLLVM", "libmujoco", "libhdf5", "libassimp", "libcrypto"}) {
    EXPECT_EQ(front.find(lib), std::string::npos) << lib << " in\n" << front;
  }
  EXPECT_NE(sim.find("libmujoco"), std::string::npos) << sim;
  EXPECT_EQ(sim.find("libOSMesa"), std::string::npos) << sim;
  EXPECT_EQ(sim.find("libLLVM"), std::string::npos) << sim;
}

}  // namespace
}  // namespace trajsim::sim::gl
