// The neighbour list changes how fast forces are found, never which.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "engine/engine.hpp"
#include "engine/list_validity.hpp"
#include "engine/pair_scan.hpp"
#include "engine/pair_search.hpp"
#include "engine/prune_skin.hpp"
#include "engine/preparation.hpp"
#include "engine/random.hpp"
#include "test_scenes.hpp"

namespace jamfarm {
namespace {

// A small sheared packing between rough plates, shared by the tests below.
const Scene& sheared_packing() {
  static const Scene s = [] {
    Box box{6, 6, 4, false};
    PreparationSpec spec = testing::lattice_plates();
    spec.kinetic_threshold = 1e-4;  // need not be fully at rest: it is sheared next
    Scene sc = prepare_packing(box, grains_for_phi(box, 0.60), paper_model(0.3), spec, 3).scene;
    Engine e(sc);
    e.set_applied_stress({2e-3, 0});
    e.run(2000);  // flowing, with sliding contacts and tangential history
    return e.scene();
  }();
  return s;
}

double max_difference(const Engine& a, const Engine& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.grain_count(); ++i)  // positions are wrapped at different rebuilds
    d = std::max(d, a.box().nearest_image(a.position(i) - b.position(i)).norm());
  return d;
}

TEST(NeighborList, SkinAndRebuildsDoNotChangeTheTrajectory) {
  EngineOptions thin, thick, every;
  thin.skin = 0.15;
  thick.skin = 0.8;
  every.skin = 0.4;
  Engine a(sheared_packing(), thin), b(sheared_packing(), thick), c(sheared_packing(), every);
  for (Engine* e : {&a, &b, &c}) e->set_applied_stress({2e-3, 0});
  for (int s = 0; s < 500; ++s) {
    a.step();
    b.step();
    c.force_neighbor_rebuild();
    c.step();
  }
  EXPECT_GT(a.timers().rebuilds, 2 * b.timers().rebuilds);
  EXPECT_EQ(c.timers().rebuilds, 501);
  // Different rebuild times re-wrap positions and reorder the sums at the
  // level of round-off (1e-16), which the flow amplifies over 500 steps; any
  // missed or spurious contact would show up as a difference of order 1e-3.
  EXPECT_LT(max_difference(a, b), 1e-9);
  EXPECT_LT(max_difference(a, c), 1e-9);
  EXPECT_NEAR(a.plate_displacement().x(), b.plate_displacement().x(), 1e-9);
}

TEST(NeighborList, ShearAwareRebuildsAreRarerAndChangeNothing) {
  // In a fast flow the whole packing moves along its velocity profile; the
  // list stays valid relative to it for many more steps than the plain
  // "anything moved skin/2" rule allows.
  EngineOptions plain, shear;
  plain.skin = shear.skin = 0.2;
  plain.shear_aware_rebuild = false;
  Engine a(sheared_packing(), plain), b(sheared_packing(), shear);
  for (Engine* e : {&a, &b}) e->set_applied_stress({2e-3, 0});
  for (int s = 0; s < 1500; ++s) {
    a.step();
    b.step();
  }
  EXPECT_GT(a.plate_velocity().x(), 5.0);  // a real flow
  // Non-affine motion is a large part of a dense flow's displacements: here
  // ~35% fewer rebuilds (30 vs 46); ~30% on the 16 x 16 x 8 reference scene.
  EXPECT_LT(4 * b.timers().rebuilds, 3 * a.timers().rebuilds);
  EXPECT_LT(max_difference(a, b), 1e-9);
  EXPECT_NEAR(a.plate_displacement().x(), b.plate_displacement().x(), 1e-9);
}

// Bit for bit: the pruned list is a subsequence of the list in its order,
// so the touching pairs reach the law in the same batches.
void expect_identical(const Engine& a, const Engine& b) {
  ASSERT_EQ(a.grain_count(), b.grain_count());
  for (std::size_t i = 0; i < a.grain_count(); ++i) {
    ASSERT_EQ(a.position(i), b.position(i)) << "grain " << i;
    ASSERT_EQ(a.velocity(i), b.velocity(i)) << "grain " << i;
    ASSERT_EQ(a.angular_velocity(i), b.angular_velocity(i)) << "grain " << i;
  }
  EXPECT_EQ(a.plate_displacement(), b.plate_displacement());
  EXPECT_EQ(a.plate_velocity(), b.plate_velocity());
  const Scene sa = a.scene(), sb = b.scene();
  ASSERT_EQ(sa.history.size(), sb.history.size());
  for (std::size_t h = 0; h < sa.history.size(); ++h) EXPECT_EQ(sa.history[h].u_t, sb.history[h].u_t);
}

TEST(NeighborList, ThePrunedListGivesTheSameTrajectoryToTheLastBit) {
  EngineOptions whole, pruned, tight;
  whole.prune_skin = 0;  // every listed pair scanned every step
  pruned.prune_skin = 0.1;
  tight.prune_skin = 0.02;  // a prune every few steps
  Engine a(sheared_packing(), whole), b(sheared_packing(), pruned), c(sheared_packing(), tight);
  for (Engine* e : {&a, &b, &c}) e->set_applied_stress({2e-3, 0});
  for (int s = 0; s < 1500; ++s) {
    a.step();
    b.step();
    c.step();
  }
  EXPECT_GT(a.plate_velocity().x(), 5.0);  // a real flow
  EXPECT_EQ(a.timers().prunes, 0);
  EXPECT_GT(b.timers().prunes, b.timers().rebuilds);
  EXPECT_GT(c.timers().prunes, 3 * b.timers().prunes);
  expect_identical(a, b);
  expect_identical(a, c);
}

TEST(PruneSkin, HalvesWhilePrunesAreRareAndReturnsWhenTheyAreFrequent) {
  PruneSkin skin;
  skin.rule_prunes_at(50, true);  // 50 steps since the start: not rare
  EXPECT_EQ(skin.now(0.1), 0.1);
  skin.rule_prunes_at(50 + PruneSkin::kRare, true);
  EXPECT_EQ(skin.now(0.1), 0.05);
  skin.other_prune_at(200);  // a rebuild's prune says nothing of the motion
  EXPECT_EQ(skin.now(0.1), 0.05);
  skin.rule_prunes_at(200 + PruneSkin::kOften, true);  // at the edge: still rare enough
  EXPECT_EQ(skin.now(0.1), 0.05);
  skin.rule_prunes_at(225 + PruneSkin::kOften - 1, true);
  EXPECT_EQ(skin.now(0.1), 0.1);
  PruneSkin fixed;
  fixed.rule_prunes_at(10 * PruneSkin::kRare, /*adapt=*/false);
  EXPECT_EQ(fixed.now(0.1), 0.1);
}

TEST(NeighborList, TheAdaptivePruneSkinChangesTheWorkNotTheTrajectory) {
  EngineOptions whole, fixed, adaptive;
  whole.prune_skin = 0;
  fixed.adapt_prune_skin = false;
  Engine a(sheared_packing(), whole), b(sheared_packing(), fixed), c(sheared_packing(), adaptive);
  for (Engine* e : {&a, &b, &c}) e->set_applied_stress({2e-4, 0});  // a slow creep: prunes are rare
  for (int s = 0; s < 3000; ++s)
    for (Engine* e : {&a, &b, &c}) e->step();
  EXPECT_GT(c.timers().prunes, b.timers().prunes);
  EXPECT_LT(c.scanned_pairs(), b.scanned_pairs());  // the thinner skin
  expect_identical(a, b);
  expect_identical(a, c);
}

TEST(NeighborList, AnEngineLoadedFromACheckpointPrunesAsRarelyAsTheOriginal) {
  // Its prune skin comes from its loaded options (once it was left at zero,
  // and the loaded engine pruned at every step: the same forces, far slower).
  Engine a(sheared_packing());
  a.set_applied_stress({2e-4, 0});
  a.run(200);
  std::stringstream saved;
  a.save_checkpoint(saved);
  Engine b = Engine::load_checkpoint(saved);
  const long before_a = a.timers().prunes, before_b = b.timers().prunes;
  a.run(500);
  b.run(500);
  EXPECT_LT(a.timers().prunes - before_a, 100);
  EXPECT_LE(b.timers().prunes - before_b, a.timers().prunes - before_a + 1);
  expect_identical(a, b);
}

TEST(NeighborList, ThePrunedListFollowsInflationAndCheckpoints) {
  // Growing grains bring pairs into contact without any motion; a checkpoint
  // loads without its pruned list and finds it again.
  EngineOptions whole, pruned;
  whole.prune_skin = 0;
  Engine a(sheared_packing(), whole), b(sheared_packing(), pruned);
  std::vector<double> d(a.grain_count());
  for (int s = 0; s < 300; ++s) {
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.diameter(i) * (1 + 2e-5);
    for (Engine* e : {&a, &b}) {
      e->set_grain_diameters(d);
      e->step();
    }
  }
  expect_identical(a, b);
  std::stringstream saved;
  b.save_checkpoint(saved);
  Engine c = Engine::load_checkpoint(saved);
  for (Engine* e : {&a, &b, &c}) e->set_applied_stress({2e-3, 0});
  for (int s = 0; s < 500; ++s)
    for (Engine* e : {&a, &b, &c}) e->step();
  expect_identical(a, b);
  expect_identical(b, c);
}

TEST(PairScan, TheVectorPathsDoWhatThePortableOnesDo) {
  // Random pairs, many at the touching distance to round-off, with images and
  // histories: both paths must give the same batches and erase the same springs.
  Random rng(11);
  const std::size_t np = 300, nk = 5000;
  std::vector<Vec3> x(np), shift(27);
  std::vector<double> radius(np);
  for (auto& p : x) p = Vec3(rng.uniform(0, 4), rng.uniform(0, 4), rng.uniform(0, 4));
  for (auto& r : radius) r = rng.uniform(0.45, 0.55);
  for (int c = 0; c < 27; ++c) shift[c] = Vec3((c % 3 - 1) * 4.0, (c / 3 % 3 - 1) * 4.0, (c / 9 - 1) * 4.0);
  std::vector<std::uint32_t> owner(nk), partner(nk);
  std::vector<std::uint8_t> state(nk);
  std::vector<Vec3> u(nk);
  std::vector<double> inv_m(np);
  for (std::size_t p = 0; p < np; ++p) inv_m[p] = p % 5 ? 1.0 / rng.uniform(0.5, 2) : 0.0;  // 0: fixed plate grains
  for (std::size_t k = 0; k < nk; ++k) {
    owner[k] = static_cast<std::uint32_t>(k * np / nk);
    std::uint32_t j = static_cast<std::uint32_t>(rng.uniform(0, static_cast<double>(np)));
    if (j >= np) j = np - 1;
    const std::uint32_t img = rng.uniform(0, 1) < 0.8 ? 13u : static_cast<std::uint32_t>(rng.uniform(0, 26.99));
    partner[k] = j | (img << NeighborList::kImageShift);
    if (k % 7 == 0) {  // exactly at contact, to the last bit of the scalar arithmetic
      x[j] = x[owner[k]] + shift[img] - Vec3(radius[owner[k]] + radius[j], 0, 0);
    }
    state[k] = rng.uniform(0, 1) < 0.5 ? NeighborList::kTouching : 0;
    u[k] = Vec3(rng.uniform(-1, 1), 0, 0);
  }
  auto run = [&](bool portable, std::vector<std::uint8_t>& st, std::vector<Vec3>& ut) {
    const PairScan s{x.data(), radius.data(), inv_m.data(), owner.data(), partner.data(), shift.data(), st.data(), ut.data()};
    std::vector<std::uint32_t> picked;
    std::vector<double> d;
    ContactBatch b;
    b.size = 0;
    for (std::uint32_t k = 0; k < nk;) {
      k = portable ? scan_pairs_portable(s, k, nk, b) : scan_pairs(s, k, nk, b);
      for (int c = 0; c < b.size; ++c) {
        picked.insert(picked.end(), {b.i[c], b.j[c], b.k[c]});
        d.insert(d.end(), {b.dx[c], b.dy[c], b.dz[c], b.ri[c], b.rj[c]});
      }
      b.size = 0;
    }
    return std::make_pair(picked, d);
  };
  std::vector<std::uint8_t> st1 = state, st2 = state;
  std::vector<Vec3> u1 = u, u2 = u;
  const auto a = run(true, st1, u1), b = run(false, st2, u2);
  EXPECT_GT(a.first.size(), 250u);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_EQ(st1, st2);
  EXPECT_EQ(u1, u2);

  // The prune (its owners' data loaded as windows when the particle count is
  // known, else as rows and gathers) and the scan of a pruned subset.
  PrunedPairs reference;
  for (auto [portable, size] : {std::pair{true, std::size_t{0}}, {false, std::size_t{0}}, {false, np}}) {
    std::vector<std::uint8_t> st_whole = state, st_pruned = state;
    std::vector<Vec3> u_whole = u, u_pruned = u;
    const auto whole = run(true, st_whole, u_whole);
    PairScan all{x.data(), radius.data(), inv_m.data(), owner.data(), partner.data(), shift.data(), st_pruned.data(), u_pruned.data()};
    all.size = size;
    PrunedPairs pp;
    (portable ? prune_pairs_portable : prune_pairs)(all, nk, 1.15, pp);
    if (portable) reference = pp;
    for (auto [got, want] : {std::pair{&pp.sx, &reference.sx}, {&pp.sy, &reference.sy}, {&pp.sz, &reference.sz},
                             {&pp.ri, &reference.ri}, {&pp.rj, &reference.rj},
                             {&pp.m_eff, &reference.m_eff}})
      EXPECT_EQ(*got, *want) << "prune, size " << size;
    EXPECT_EQ(pp.owner, reference.owner);
    EXPECT_EQ(pp.partner, reference.partner);
    EXPECT_EQ(pp.slot, reference.slot);
    EXPECT_GT(pp.size(), a.first.size() / 3);
    EXPECT_LT(pp.size(), nk / 2);
    PairScan sub = all;
    sub.pruned = &pp;
    sub.size = np;  // owners in runs of ~17 pairs: the vector path loads them as windows, as rows near the end
    std::vector<std::uint32_t> picked;
    std::vector<double> dd;
    ContactBatch cb;
    cb.size = 0;
    const auto n = static_cast<std::uint32_t>(pp.slot.size());
    for (std::uint32_t k = 0; k < n;) {
      k = portable ? scan_pairs_portable(sub, k, n, cb) : scan_pairs(sub, k, n, cb);
      for (int c = 0; c < cb.size; ++c) {
        picked.insert(picked.end(), {cb.i[c], cb.j[c], cb.k[c]});
        dd.insert(dd.end(), {cb.dx[c], cb.dy[c], cb.dz[c], cb.ri[c], cb.rj[c]});
        // The effective mass the prune stored, as the gather computes it.
        ASSERT_EQ(cb.m_eff[c], 1.0 / (inv_m[cb.i[c]] + inv_m[cb.j[c]]));
      }
      cb.size = 0;
    }
    EXPECT_EQ(picked, whole.first) << (portable ? "portable" : "vector");
    EXPECT_EQ(dd, whole.second);
    EXPECT_EQ(st_pruned, st_whole);
    EXPECT_EQ(u_pruned, u_whole);
  }

  // The kinematics gathered for the law, every batch length up to the capacity.
  std::vector<Vec3> v(np), w(np);
  for (std::size_t p = 0; p < np; ++p) {
    v[p] = Vec3(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9));
    w[p] = Vec3(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9));
  }
  // Owners scattered (loaded as rows), and grouped as in a batch from the
  // list, up to the array's end (loaded as windows, as rows at the end);
  // partners and springs as rows, the arrays' last ones among them (the
  // rows' masked loads stay inside the arrays), masked gathers in the last,
  // partial group of eight.
  for (bool grouped : {false, true})
  for (int len : {1, 7, 8, 9, 57, ContactBatch::kCapacity}) {
    ContactBatch p, q;
    p.size = q.size = len;
    for (int c = 0; c < len; ++c) {
      p.i[c] = q.i[c] = static_cast<std::uint32_t>(grouped ? np - 1 - (len - 1 - c) * 2 / 5 : (c * 37) % np);
      p.j[c] = q.j[c] = static_cast<std::uint32_t>((c * 91 + 1) % np);
      p.k[c] = q.k[c] = static_cast<std::uint32_t>((c * 13) % nk);
      if (c % 8 == 3) p.j[c] = q.j[c] = static_cast<std::uint32_t>(np - 1);
      if (c % 8 == 5) p.k[c] = q.k[c] = static_cast<std::uint32_t>(nk - 1);
      p.ri[c] = q.ri[c] = radius[p.i[c]];
      p.rj[c] = q.rj[c] = radius[p.j[c]];
    }
    gather_kinematics_portable(p, v.data(), w.data(), inv_m.data(), u.data());
    gather_kinematics(q, v.data(), w.data(), inv_m.data(), u.data(), np);
    for (int c = 0; c < len; ++c)
      for (auto [a1, a2] : {std::pair{p.vx, q.vx}, {p.vy, q.vy}, {p.vz, q.vz}, {p.m_eff, q.m_eff}, {p.wx, q.wx},
                            {p.wy, q.wy}, {p.wz, q.wz}, {p.ux, q.ux}, {p.uy, q.uy}, {p.uz, q.uz}})
        ASSERT_EQ(a1[c], a2[c]) << "pair " << c << " of " << len << (grouped ? ", grouped" : "");
  }
}

TEST(PairSearch, TheVectorPathFindsWhatThePortableOneAndBruteForceFind) {
  // Random grains and plate grains in a box periodic in x and y, some exactly
  // at the cutoff to the last bit: both paths find the same pairs in the same
  // order, and these are every pair (not plate-plate) closer than the cutoff.
  Random rng(5);
  const Box box{7.5, 6.5, 5, false};
  const std::size_t n = 900, n_mobile = 700;
  const double cutoff = 1.3;
  std::vector<Vec3> x(n);
  for (auto& p : x) p = Vec3(rng.uniform(0, box.lx), rng.uniform(0, box.ly), rng.uniform(0, box.lz));
  for (std::size_t a = 0; a + 1 < n; a += 9) {  // b at exactly the cutoff from a, along x when it stays inside
    const Vec3 at = x[a] + Vec3(cutoff, 0, 0);
    if (at.x() < box.lx) x[a + 1] = at;
  }
  CellList cells;
  cells.build(box, x, cutoff);
  std::array<Vec3, 27> shift;
  for (int c = 0; c < 27; ++c) shift[c] = image_shift(box, c);
  FoundPairs portable, vector;
  search_pairs_portable(cells, x, n_mobile, cutoff, shift, portable);
  search_pairs(cells, x, n_mobile, cutoff, shift, vector);
  ASSERT_EQ(portable.size, vector.size);
  ASSERT_GT(portable.size, 1000u);
  for (std::size_t q = 0; q < portable.size; ++q) {
    ASSERT_EQ(portable.owner[q], vector.owner[q]) << "pair " << q;
    ASSERT_EQ(portable.partner[q], vector.partner[q]) << "pair " << q;
  }

  std::set<std::pair<std::uint32_t, std::uint32_t>> found, expected;
  for (std::size_t q = 0; q < portable.size; ++q) {
    const std::uint32_t i = portable.owner[q], j = portable.partner[q] & NeighborList::kIndexMask;
    EXPECT_LT(i, n_mobile) << "plate grains own no pair";
    EXPECT_TRUE(j >= n_mobile || i < j) << "a pair of grains is owned by the lower";
    const Vec3 d = x[i] - x[j] + shift[portable.partner[q] >> NeighborList::kImageShift];
    EXPECT_LT(d.norm(), cutoff + 1e-12) << "the image code gives the separation found";
    EXPECT_TRUE(found.insert({i, j}).second) << "each pair once";
  }
  std::size_t borderline = 0;
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n; ++b) {
      if (a >= n_mobile && b >= n_mobile) continue;
      const double r = box.nearest_image(x[a] - x[b]).norm();
      if (std::abs(r - cutoff) < 1e-12) {
        ++borderline;
        continue;  // either way, by round-off
      }
      if (r < cutoff) expected.insert({a, b});
    }
  EXPECT_GT(borderline, 20u);
  for (const auto& p : expected) EXPECT_TRUE(found.count(p)) << p.first << "-" << p.second << " missed";
  std::size_t extra = 0;
  for (const auto& p : found) extra += !expected.count(p);
  EXPECT_LE(extra, borderline);
}

TEST(ListValidity, TheVectorMaximumOfTheResidualsIsThePortableOne) {
  // The shear bound's largest residual, for every count of grains mod 8.
  Random rng(3);
  std::vector<Vec3> x(203), x0(203);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x0[i] = Vec3(rng.uniform(0, 16), rng.uniform(0, 16), rng.uniform(0, 8));
    x[i] = x0[i] + Vec3(0.02 * x0[i].z() + rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
  }
  const Vec2 a(0.02, -0.001), b(0.003, 0.001);
  EXPECT_EQ(max_residual2(x.data(), x0.data(), 0, a, b), 0.0);
  for (std::size_t n = 1; n <= x.size(); ++n)
    ASSERT_EQ(max_residual2(x.data(), x0.data(), n, a, b), max_residual2_reference(x.data(), x0.data(), n, a, b));
  for (std::size_t n : {8, 21, 203})
    for (std::size_t g = 0; g < n; ++g)
      for (int c = 0; c < 3; ++c) {  // the largest at each grain (each lane, the tail) and in each component
        const Vec3 kept = x[g];
        x[g] = x0[g] + Vec3::Unit(c);
        const double got = max_residual2(x.data(), x0.data(), n, a, b);
        ASSERT_EQ(got, max_residual2_reference(x.data(), x0.data(), n, a, b)) << n << " grains, at " << g << ", " << c;
        ASSERT_GT(got, 0.5);
        x[g] = kept;
      }
}

TEST(NeighborList, HistorySurvivesRebuildsAndSceneRoundTrip) {
  const Scene& s = sheared_packing();
  ASSERT_GT(s.history.size(), 10u);  // frictional contacts with stored springs
  // A new engine from the snapshot continues exactly like the original would
  // (up to the rebuild at construction): the springs were carried.
  Engine e(s);
  const Scene again = e.scene();
  ASSERT_EQ(again.history.size(), s.history.size());
  for (std::size_t k = 0; k < s.history.size(); ++k) {
    EXPECT_EQ(again.history[k].i, s.history[k].i);
    EXPECT_EQ(again.history[k].j, s.history[k].j);
    EXPECT_EQ(again.history[k].u_t, s.history[k].u_t);
  }
}

TEST(NeighborList, SmallPeriodicBoxIsRejectedClearly) {
  Scene s = testing::periodic_box(2.5, paper_model(0.1));
  s.grains.add(Vec3(1, 1, 1));
  try {
    Engine e(s);
    FAIL() << "a box of fewer than 3 cells must be rejected";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("fewer than 3 neighbour cells"), std::string::npos) << err.what();
  }
}

TEST(NeighborList, SpatialOrderIsOnlyAnOptimisation) {
  EngineOptions sorted, unsorted;
  unsorted.sort_every = 0;
  Engine a(sheared_packing(), sorted), b(sheared_packing(), unsorted);
  for (Engine* e : {&a, &b}) {
    e->set_applied_stress({2e-3, 0});
    e->run(300);
  }
  EXPECT_LT(max_difference(a, b), 1e-9);
}

}  // namespace
}  // namespace jamfarm
