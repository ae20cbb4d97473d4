// The paper's three rods at the paper's depth with the wedge model: drag and lift.
// Build: part of the project (examples/), or copy with find_package(grft) and grft::core.
#include <cstdio>

#include <grft/grft.hpp>

int main() {
  using namespace grft;
  const Medium2D medium = WedgeModel(WedgeParameters::ding2011()).to_table(1.0);
  const Placement2D where{/*depth=*/0.04, /*length=*/0.10};
  const CrossSection shapes[] = {CrossSection::cylinder(0.0254), CrossSection::square(0.0254),
                                 CrossSection::half_cylinder(0.0254)};
  for (const auto& s : shapes) {
    const Wrench2D w = integrate(medium, s.discretise(256), where);
    std::printf("%-14s Fx = %8.3f N  Fz = %7.3f N\n", s.name().c_str(), w.Fx, w.Fz);
  }
}
