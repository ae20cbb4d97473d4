// Built against an installed grft through find_package(grft COMPONENTS mujoco): MuJoCo found on
// this machine by the package (no paths of grft's build machine). A model declaring its geom in
// XML gets the law it names.
#include <grft/mujoco/adapter.hpp>

#include <cstdio>
#include <fstream>

int main() {
  {
    std::ofstream o("consumer.xml");
    o << "<mujoco><custom><text name='grft:b' data='model=li2013 zeta=2e5'/></custom>"
         "<asset><mesh name='m' vertex='0 0 0  1 0 0  0 1 0  0 0 1'/></asset>"
         "<worldbody><body><freejoint/><geom name='b' type='mesh' mesh='m'/></body></worldbody></mujoco>";
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML("consumer.xml", nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "%s\n", err);
    return 2;
  }
  const auto specs = grft::mujoco::geoms_from_model(m);
  const bool ok = specs.size() == 1 && std::get<grft::Li3D>(specs[0].medium).law().zeta() == 2e5;
  mj_deleteModel(m);
  return ok ? 0 : 1;
}
