// The analytic contact (sim/contact_force.hpp) against Simbody's own compliant contact on the same pairs:
// a free sphere on Simbody's half-space and against another sphere (Hertz, the same law: agreement to
// rounding), and on a fine triangle mesh of a brick (elastic foundation: the analytic force is the mesh's
// continuum limit, so they agree to the mesh's discretization); and the laws' energies against their forces.
#include "contact_force.hpp"
#include "state_map.hpp"
#include "table_mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <memory>

using namespace dmc;
using namespace dmc::sim;

namespace {

const contact::Material kRobot{1e7, 1.0, 0.8, 0.6, 0.0};
const contact::Material kEnvironment{5e7, 1.0, 0.8, 0.6, 0.1};
contact::Material frictionless(contact::Material m) {
  m.staticFriction = m.dynamicFriction = m.viscousFriction = 0.0;
  return m;
}

SimTK::ContactMaterial simbodyMaterial(const contact::Material& m) {
  return SimTK::ContactMaterial(m.stiffness, m.dissipation, m.staticFriction, m.dynamicFriction, m.viscousFriction);
}

/// A free sphere (radius r) against ground geometry, both with Simbody's compliant contact and, on the same
/// bodies, the analytic element (evaluated, not applied).
struct Scene {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  SimTK::MobilizedBodyIndex ball, other;
  std::unique_ptr<AnalyticContact> analytic;
  SimTK::State state;
  double r = 0.04;

  enum Ground { HalfSpace, Brick, Sphere };
  Scene(Ground g, double meshEdge = 0.002, bool friction = true, MeshTriangulation split = MeshTriangulation::Diagonal) {
    const contact::Material robot = friction ? kRobot : frictionless(kRobot);
    const contact::Material environment = friction ? kEnvironment : frictionless(kEnvironment);
    contact.setTransitionVelocity(0.01);
    SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia::sphere(r)));
    body.addContactSurface(SimTK::Transform(), SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(r), simbodyMaterial(robot)));
    ball = SimTK::MobilizedBody::Free(matter.updGround(), body).getMobilizedBodyIndex();
    std::vector<ContactSite> sites{{ContactSite::Robot, ball, Vec3::Zero(), r, robot}};
    ContactEnvironment env;
    env.material = environment;
    SimTK::Body& ground = matter.updGround().updBody();
    if (g == HalfSpace) {
      ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
                               SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), simbodyMaterial(environment)));
      env.ground = true;
    } else if (g == Brick) {
      const SimTK::Vec3 half(0.1, 0.1, 0.05);
      SimTK::ContactSurface top(SimTK::ContactGeometry::TriangleMesh(brickMesh(fromSim(half), meshEdge, split)),
                                simbodyMaterial(environment), 0.02);
      ground.addContactSurface(SimTK::Transform(SimTK::Vec3(0, 0, -0.05)), top);
      env.table = true;
      env.tableCenter = Vec3(0, 0, -0.05);
      env.tableHalf = fromSim(half);
      env.layerThickness = 0.02;
    } else {
      // A second free sphere (a "pendulum": kind Free), radius 0.08, the environment's material.
      SimTK::Body::Rigid bob(SimTK::MassProperties(15.0, SimTK::Vec3(0), SimTK::UnitInertia::sphere(0.08)));
      bob.addContactSurface(SimTK::Transform(),
                            SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(0.08), simbodyMaterial(environment)));
      other = SimTK::MobilizedBody::Free(matter.updGround(), bob).getMobilizedBodyIndex();
      sites.push_back({ContactSite::Free, other, Vec3::Zero(), 0.08, environment});
    }
    system.realizeTopology();
    state = system.getDefaultState();
    analytic = std::make_unique<AnalyticContact>(matter, sites, env);
  }

  /// The ball's centre at p with velocity v and angular velocity w (world); the other sphere at rest at 0.
  void place(const Vec3& p, const Vec3& v, const Vec3& w) {
    matter.getMobilizedBody(ball).setQToFitTransform(state, SimTK::Transform(toSim(p)));
    matter.getMobilizedBody(ball).setUToFitVelocity(state, SimTK::SpatialVec(toSim(w), toSim(v)));
    system.realize(state, SimTK::Stage::Position);
    state.autoUpdateDiscreteVariables();
    system.realize(state, SimTK::Stage::Dynamics);
  }

  /// Simbody's force on the ball (world) and where it acts; false when Simbody reports no force.
  bool simbodyForce(Vec3& force, Vec3& point, Vec3& moment) const {
    if (contact.getNumContactForces(state) != 1) return false;
    const SimTK::ContactForce& f = contact.getContactForce(state, 0);
    const SimTK::Contact& c = tracker.getActiveContacts(state).getContactById(f.getContactId());
    const SimTK::ContactSurfaceIndex ballSurface = tracker.getContactSurfaceIndex(ball, 0);
    const double sign = c.getSurface2() == ballSurface ? 1.0 : -1.0;
    force = sign * fromSim(f.getForceOnSurface2()[1]);
    moment = sign * fromSim(f.getForceOnSurface2()[0]);
    point = fromSim(f.getContactPoint());
    return true;
  }
  bool analyticForce(Vec3& force, Vec3& point) const {
    std::vector<SiteContact> out;
    analytic->evaluate(state, out);
    if (out.size() != 1) return false;
    force = out[0].force;
    point = out[0].point;
    return true;
  }
};

struct Case {
  double depth;
  Vec3 velocity, omega;
};

const Case kCases[] = {
    {0.0005, Vec3::Zero(), Vec3::Zero()},
    {0.002, Vec3(0, 0, -0.05), Vec3::Zero()},           // pressing in
    {0.002, Vec3(0, 0, 0.05), Vec3::Zero()},            // leaving
    {0.001, Vec3(0.004, -0.002, 0.0), Vec3::Zero()},    // sticking (below the transition velocity)
    {0.002, Vec3(-0.006, 0.003, 0.0), Vec3::Zero()},    // sticking, deeper
    {0.001, Vec3(0.03, 0.01, -0.01), Vec3::Zero()},     // sliding (Stribeck's fall to dynamic)
    {0.0015, Vec3(0.2, 0.0, 0.0), Vec3(0.0, 3.0, 0.5)},  // sliding fast and spinning
};

}  // namespace

TEST(AnalyticContact, SphereOnAHalfSpaceIsSimbodysHertzContact) {
  Scene s(Scene::HalfSpace);
  for (const Case& c : kCases) {
    s.place(Vec3(0.1, -0.2, s.r - c.depth), c.velocity, c.omega);
    Vec3 fs, ps, ms, fa, pa;
    ASSERT_TRUE(s.simbodyForce(fs, ps, ms));
    ASSERT_TRUE(s.analyticForce(fa, pa));
    EXPECT_LT((fa - fs).norm(), 1e-9 * fs.norm()) << "depth " << c.depth << ": " << fa.transpose() << " vs " << fs.transpose();
    EXPECT_LT((pa - ps).norm(), 1e-12) << "depth " << c.depth;
    EXPECT_LT(ms.norm(), 1e-12);  // Hertz acts at a point
  }
}

TEST(AnalyticContact, SphereAgainstASphereIsSimbodysHertzContact) {
  Scene s(Scene::Sphere);
  s.matter.getMobilizedBody(s.other).setQToFitTransform(s.state, SimTK::Transform());
  for (const Case& c : kCases) {
    // The ball below-left of the bob, overlapping by `depth` along a slanted line.
    const Vec3 dir = Vec3(1, 2, -2).normalized();
    s.place(dir * (0.08 + s.r - c.depth), c.velocity, c.omega);
    Vec3 fs, ps, ms, fa, pa;
    ASSERT_TRUE(s.simbodyForce(fs, ps, ms));
    ASSERT_TRUE(s.analyticForce(fa, pa));
    EXPECT_LT((fa - fs).norm(), 1e-9 * fs.norm()) << "depth " << c.depth << ": " << fa.transpose() << " vs " << fs.transpose();
    // The point divides the overlap by the deformation shares, whichever surface Simbody takes first.
    EXPECT_LT((pa - ps).norm(), 1e-12);
  }
}

TEST(AnalyticContact, SphereOnAFineBrickMeshIsTheElasticFoundationsContinuumLimit) {
  // 3.9 mm faces (mesh_edge_length 0.002; createBrickMesh's resolution 50 over the 0.2 m edge) under a patch
  // of 6 to 12 mm radius: the mesh's force is the face sum of the law the
  // analytic element integrates. Springs, dissipation and their integral first, without friction.
  {
    Scene s(Scene::Brick, 0.002, /*friction=*/false);
    for (const Case& c : kCases) {
      if (c.depth < 0.001) continue;  // a 4 mm patch spans too few faces to be a continuum
      s.place(Vec3(0.003, -0.004, s.r - c.depth), c.velocity, c.omega);
      Vec3 fs, ps, ms, fa, pa;
      ASSERT_TRUE(s.simbodyForce(fs, ps, ms));
      ASSERT_TRUE(s.analyticForce(fa, pa));
      EXPECT_NEAR(fa.z(), fs.z(), 0.02 * fs.z()) << "depth " << c.depth << " vz " << c.velocity.z();
      EXPECT_LT(Vec3(pa - ps).head<2>().norm(), 0.002) << "depth " << c.depth;  // the patch centre, to a face
    }
  }
  // Friction: the same coefficient of the same normal force, against the same slip. Only tangential motion:
  // Simbody's springs point radially, so a normal approach slips them radially and its per-face friction
  // then pushes back along the approach too (about +17 % normal force pressing in at 5 cm/s, -17 % leaving);
  // the analytic patch has friction from its tangential slip alone.
  Scene s(Scene::Brick, 0.002, /*friction=*/true);
  for (const Case& c : kCases) {
    if (c.depth < 0.001 || c.velocity.z() != 0.0) continue;
    s.place(Vec3(0.003, -0.004, s.r - c.depth), c.velocity, c.omega);
    Vec3 fs, ps, ms, fa, pa;
    ASSERT_TRUE(s.simbodyForce(fs, ps, ms));
    ASSERT_TRUE(s.analyticForce(fa, pa));
    EXPECT_NEAR(fa.z(), fs.z(), 0.02 * fs.z()) << "depth " << c.depth;
    const Vec3 ts(fs.x(), fs.y(), 0), ta(fa.x(), fa.y(), 0);
    EXPECT_NEAR(ta.norm(), ts.norm(), 0.02 * ts.norm() + 0.01 * fs.z()) << "depth " << c.depth;
    EXPECT_GT(ta.normalized().dot(ts.normalized()), 0.999);
  }
}

// Simbody splits every quad of the brick along the same diagonal, so the mesh is not its own mirror image:
// a sphere pressed in at (x, y) and at (x, -y), where the 1 cm grid is symmetric, meets springs at different
// places. Split around the quads' centres, the same faces are mirror symmetric, and the mirrored contact
// gets the mirrored force. At either split the continuum limit holds on fine faces (the test above, and
// here the centroid split on 3.9 mm faces against the analytic force).
TEST(MeshContact, OnlyTheCentroidSplitIsMirrorSymmetric) {
  // mesh_edge_length 0.01 on this 0.2 m brick: 18 mm faces (createBrickMesh spreads resolution 10 over the
  // whole edge), as coarse as the scenarios' 19.7 mm; a patch of 12.6 mm radius.
  const double depth = 0.002;
  auto asymmetry = [&](MeshTriangulation split) {
    Scene s(Scene::Brick, 0.01, /*friction=*/false, split);
    Vec3 f[2], p, m;
    for (int k = 0; k < 2; ++k) {
      s.place(Vec3(0.003, k == 0 ? 0.0037 : -0.0037, s.r - depth), Vec3::Zero(), Vec3::Zero());
      EXPECT_TRUE(s.simbodyForce(f[k], p, m));
    }
    const Vec3 mirrored(f[1].x(), -f[1].y(), f[1].z());
    return (f[0] - mirrored).norm() / f[0].norm();
  };
  const double diagonal = asymmetry(MeshTriangulation::Diagonal), centroid = asymmetry(MeshTriangulation::Centroid);
  EXPECT_LT(centroid, 1e-9);
  EXPECT_GT(diagonal, 0.05) << "Simbody's split: the mirrored contact's force differs";  // measured 0.114
  Scene fine(Scene::Brick, 0.002, /*friction=*/false, MeshTriangulation::Centroid);
  fine.place(Vec3(0.003, -0.004, fine.r - depth), Vec3::Zero(), Vec3::Zero());
  Vec3 fs, ps, ms, fa, pa;
  ASSERT_TRUE(fine.simbodyForce(fs, ps, ms));
  ASSERT_TRUE(fine.analyticForce(fa, pa));
  EXPECT_NEAR(fa.z(), fs.z(), 0.02 * fs.z());
  std::printf("mirror asymmetry of an 18 mm mesh's force: diagonal split %.2e, centroid split %.2e\n", diagonal, centroid);
}

TEST(AnalyticContact, TheLawsEnergiesAreTheirForcesIntegrals) {
  const contact::PairLaw hz = contact::hertzPair(kEnvironment, kRobot);
  const contact::PairLaw ef = contact::foundationPair(kRobot, kEnvironment, 0.02);
  const double r = 0.04;
  for (double d : {1e-4, 1e-3, 3e-3, 1e-2}) {
    const double h = 1e-7;
    const double fh = (contact::hertzEnergy(hz, r, d + h) - contact::hertzEnergy(hz, r, d - h)) / (2 * h);
    EXPECT_NEAR(fh, contact::hertzNormal(hz, r, d, 0.0), 1e-6 * fh);
    const double fe = (contact::foundationEnergy(ef, r, d + h) - contact::foundationEnergy(ef, r, d - h)) / (2 * h);
    EXPECT_NEAR(fe, contact::foundationNormal(ef, r, d, 0.0), 1e-6 * fe);
  }
  // No force out of contact, none pulling when leaving fast.
  EXPECT_EQ(contact::hertzNormal(hz, r, -1e-3, 0.0), 0.0);
  EXPECT_EQ(contact::foundationNormal(ef, r, 1e-3, -10.0), 0.0);
}

// The damping the element reports (SiteContact::damping, what the contact-implicit integrators use) is
// minus the force's derivative in the sphere's velocity, by central differences: along the normal (the
// dissipation's rate) and on every tangential velocity (friction's rise and its turning), on every kind of
// pair, sticking, sliding, spinning -- except the Stribeck fall's negative slope along the slip, which it
// leaves out by design (it feeds energy). Friction's change with the normal force, also left out, acts
// only through the normal velocity's column.
TEST(AnalyticContact, ItsDampingIsTheForcesVelocityDerivative) {
  for (const Scene::Ground g : {Scene::HalfSpace, Scene::Brick, Scene::Sphere}) {
    Scene s(g);
    if (g == Scene::Sphere) s.matter.getMobilizedBody(s.other).setQToFitTransform(s.state, SimTK::Transform());
    const contact::PairLaw law = g == Scene::Brick ? contact::foundationPair(kRobot, kEnvironment, 0.02)
                                                   : contact::hertzPair(kEnvironment, kRobot);
    const Vec3 dir = Vec3(1, 2, -2).normalized();
    int falls = 0;
    for (const Case& c : kCases) {
      const Vec3 p = g == Scene::Sphere ? Vec3(dir * (0.08 + s.r - c.depth)) : Vec3(0.003, -0.004, s.r - c.depth);
      const Vec3 n = g == Scene::Sphere ? Vec3(-dir) : Vec3::UnitZ();  // the pair's normal (either sign)
      s.place(p, c.velocity, c.omega);
      std::vector<SiteContact> out;
      s.analytic->evaluate(s.state, out);
      ASSERT_EQ(out.size(), 1u);
      const Mat3 D = out[0].damping;
      EXPECT_LT((D - D.transpose()).norm(), 1e-12 * D.norm());
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Mat3>(D).eigenvalues().minCoeff(), -1e-9 * D.norm());
      Mat3 J;  // d force / d velocity
      const double h = 1e-7;
      for (int i = 0; i < 3; ++i) {
        Vec3 f[2], point;
        for (int k = 0; k < 2; ++k) {
          s.place(p, c.velocity + (k ? h : -h) * Vec3::Unit(i), c.omega);
          ASSERT_TRUE(s.analyticForce(f[k], point));
        }
        J.col(i) = (f[1] - f[0]) / (2 * h);
      }
      // The fall's slope along the slip, which D leaves out.
      const Mat3 P = Mat3::Identity() - n * n.transpose();
      const Vec3 slip = P * (c.velocity + c.omega.cross(out[0].point - p));
      Mat3 fall = Mat3::Zero();
      if (slip.norm() > 0.0) {
        const double slope = contact::stribeckSlope(law, slip.norm(), 0.01);
        const Vec3 t = slip.normalized();
        if (slope < 0.0) ++falls;
        fall = std::abs(out[0].force.dot(n)) * std::min(0.0, slope) * t * t.transpose();
      }
      const double scale = D.norm() + fall.norm();
      EXPECT_LT(((-J - D - fall) * P).norm(), 1e-5 * scale) << "ground " << g << " depth " << c.depth << "\n" << -J << "\n" << D;
      EXPECT_NEAR(n.dot(-J * n), n.dot(D * n), 1e-5 * scale) << "ground " << g << " depth " << c.depth;
    }
    if (g == Scene::Sphere) {
      EXPECT_EQ(falls, 1);  // the slanted normal puts one case on the fall
    }
  }
}

TEST(AnalyticContact, PairsARobotSphereOnlyWithFreeSpheresAndEachPairOnce) {
  // Seven spheres in a row, each overlapping its neighbours by 1 cm (two apart they do not touch): robot,
  // robot, free, free, robot, sensor plane, free. Robot and plane spheres touch free bodies only (the
  // robot's self-contact and its planes' are not simulated); a pair of free spheres is reported once, on
  // the lower index.
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const double r = 0.05, pitch = 0.09;
  const ContactSite::Kind kinds[] = {ContactSite::Robot, ContactSite::Robot,       ContactSite::Free, ContactSite::Free,
                                     ContactSite::Robot, ContactSite::SensorPlane, ContactSite::Free};
  std::vector<ContactSite> sites;
  for (int i = 0; i < 7; ++i) {
    SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia::sphere(r)));
    const SimTK::MobilizedBody::Free b(matter.updGround(), SimTK::Transform(SimTK::Vec3(pitch * i, 0, 1)), body,
                                       SimTK::Transform());
    sites.push_back({kinds[i], b.getMobilizedBodyIndex(), Vec3::Zero(), r, kRobot});
  }
  system.realizeTopology();
  SimTK::State state = system.getDefaultState();
  system.realize(state, SimTK::Stage::Velocity);
  AnalyticContact analytic(matter, sites, ContactEnvironment{});
  std::vector<SiteContact> out;
  analytic.evaluate(state, out);
  std::vector<std::pair<int, int>> pairs;
  for (const SiteContact& c : out) pairs.emplace_back(c.site, c.other);
  // Not 0-1 (two robot spheres) nor 4-5 (robot and plane); 2-3 once; 3-4 as 4-3, on the robot's sphere.
  const std::vector<std::pair<int, int>> expected{{1, 2}, {2, 3}, {4, 3}, {5, 6}};
  EXPECT_EQ(pairs, expected);
  for (const SiteContact& c : out) EXPECT_GT(c.force.norm(), 0.0) << c.site << "-" << c.other;
}
