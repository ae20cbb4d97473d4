// A rod dragged through sand in MuJoCo with grft's forces: examples/mujoco/drag.xml (a slide
// joint driven by a velocity servo at 0.1 m/s, centre 12.5 PD deep; the mesh is grft's
// cylinder primitive written by grft::write_stl). Prints the steady drag against grft's direct
// prediction and the cost per step with and without the adapter (median of 5 runs of 2000 steps).
//   grft_mujoco_drag [examples/mujoco/drag.xml]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <grft/grft.hpp>
#include <grft/mujoco/adapter.hpp>

int main(int argc, char** argv) {
  const char* xml = argc > 1 ? argv[1] : GRFT_SOURCE_DIR "/examples/mujoco/drag.xml";
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml, nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "grft_mujoco_drag: cannot load %s: %s\n", xml, err);
    return 2;
  }
  mjData* d = mj_makeData(m);
  try {
    grft::mujoco::Adapter adapter(m, {{"rod", grft::PlateTable3D(grft::WedgeModel().to_table(1.0))}});
    auto run = [&](bool with) {
      mj_resetData(m, d);
      d->ctrl[0] = 0.1;
      if (with) adapter.install();
      else grft::mujoco::Adapter::uninstall();
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 2000; ++i) mj_step(m, d);
      return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 2000;
    };
    std::vector<double> with, without;
    for (int r = 0; r < 5; ++r) {
      without.push_back(run(false));
      with.push_back(run(true));
    }
    std::sort(with.begin(), with.end());
    std::sort(without.begin(), without.end());
    const auto& s = adapter.state()[0];
    std::printf("rod: %zu elements; x = %.4f m, v = %.5f m/s after 2000 steps\n", adapter.surface(0).size(),
                d->qpos[0], d->qvel[0]);
    std::printf("grft wrench: F = (%.4f, %.4f, %.4f) N; servo force %.4f N (steady: balances F_x)\n", s.wrench.F.x(),
                s.wrench.F.y(), s.wrench.F.z(), d->actuator_force[0]);
    std::printf("cost per step: %.2f us with grft, %.2f us without (median of 5 x 2000 steps)\n", with[2], without[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grft_mujoco_drag: %s\n", e.what());
    mj_deleteData(d);
    mj_deleteModel(m);
    return 1;
  }
  grft::mujoco::Adapter::uninstall();
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
