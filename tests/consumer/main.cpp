#include <dmc/dmc.hpp>
#include <dmc/urdf.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const dmc::Model model = dmc::urdf::loadRobot(argv[1]);
  dmc::Data data(model);
  const dmc::VecX q = dmc::neutral(model);
  const dmc::VecX& g = dmc::computeGeneralizedGravity(model, data, q);
  std::printf("nv %d mass %.2f kg |g| %.2f\n", model.nv, model.totalMass(), g.norm());
  return 0;
}
