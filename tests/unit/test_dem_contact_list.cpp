// The DEM's contact list (lib/dem_contact_list.hpp): which pairs touch, what a contact that
// opens books, and what a rebuild carries over.
#include <gtest/gtest.h>

#include "dem_contact_list.hpp"

using namespace sj;

namespace {

// Three unit spheres on a line in a box of 10: 0-1 overlapping by 0.01, 1-2 apart by 0.5, and
// sphere 2 within the skin of 1.
struct Line {
  Box box = Box::cubic(10);
  Positions x{Vec3(1, 5, 5), Vec3(1.99, 5, 5), Vec3(3.49, 5, 5)};
  std::vector<double> d{1, 1, 1};
};

size_t index_of(const DemContactList& list, int i, int j) {
  for (size_t k = 0; k < list.pairs().size(); ++k)
    if (list.pairs()[k].i == i && list.pairs()[k].j == j) return k;
  return (size_t)-1;
}

}  // namespace

TEST(DemContactList, FindsTheTouchingPairsAmongTheListedOnes) {
  Line s;
  DemContactList list(true);
  list.rebuild(s.box, s.x, 1 + 0.6);   // cutoff: the largest diameter plus a skin of 0.6
  ASSERT_EQ(list.pairs().size(), 2u);  // 0-1 and 1-2 (1.5 apart); 0-2 (2.49) is not listed
  std::vector<int> hit(list.pairs().size());
  const size_t nc = list.find_touching(s.x, s.d, hit.data());
  ASSERT_EQ(nc, 1u);
  EXPECT_EQ(list.pairs()[(size_t)hit[0]].i, 0);
  EXPECT_EQ(list.pairs()[(size_t)hit[0]].j, 1);
  EXPECT_EQ(list.springs().size(), 2u);
  EXPECT_TRUE(DemContactList(false).springs().empty());
}

TEST(DemContactList, AContactThatOpensLosesItsSpringsEnergyAndIsCountedOpen) {
  Line s;
  DemContactList list(true);
  list.rebuild(s.box, s.x, 1.6);
  std::vector<int> hit(list.pairs().size());
  size_t nc = list.find_touching(s.x, s.d, hit.data());
  EXPECT_EQ(list.open_contacts(hit.data(), nc, 2.0), 0.0);  // nothing touched before
  list.mark_initial(hit.data(), nc);
  EXPECT_EQ(list.initial_contacts(), 1);
  const size_t k01 = index_of(list, 0, 1);
  list.springs()[k01] = Vec3(0, 3e-3, 4e-3);  // |s| = 5e-3
  // Still touching: nothing is lost.
  nc = list.find_touching(s.x, s.d, hit.data());
  EXPECT_EQ(list.open_contacts(hit.data(), nc, 2.0), 0.0);
  EXPECT_EQ(list.surviving(), 1);
  // Sphere 1 moves off: the contact opens, kt |s|^2 / 2 = 2.5e-5 is lost, the spring is zero.
  s.x[1] = Vec3(2.05, 5, 5);
  nc = list.find_touching(s.x, s.d, hit.data());
  EXPECT_EQ(nc, 0u);
  EXPECT_DOUBLE_EQ(list.open_contacts(hit.data(), nc, 2.0), 0.5 * 2.0 * 25e-6);
  EXPECT_EQ(list.springs()[k01], Vec3::Zero());
  EXPECT_EQ(list.surviving(), 0);
  // Closing again does not revive an initial contact.
  s.x[1] = Vec3(1.99, 5, 5);
  nc = list.find_touching(s.x, s.d, hit.data());
  list.open_contacts(hit.data(), nc, 2.0);
  EXPECT_EQ(list.surviving(), 0);
}

TEST(DemContactList, ARebuildCarriesSpringsInitialContactsAndTouchingOver) {
  Line s;
  DemContactList list(true);
  list.rebuild(s.box, s.x, 1.6);
  std::vector<int> hit(list.pairs().size());
  size_t nc = list.find_touching(s.x, s.d, hit.data());
  list.open_contacts(hit.data(), nc, 2.0);
  list.mark_initial(hit.data(), nc);
  list.springs()[index_of(list, 0, 1)] = Vec3(0, 1e-3, 0);
  // Sphere 2 comes closer to sphere 0 than the cutoff: pair 0-2 enters the list between 0-1
  // and 1-2, so 1-2 moves up one index; each pair's state follows the pair.
  s.x[2] = Vec3(2.5, 5, 5);
  list.rebuild(s.box, s.x, 1.6);
  EXPECT_EQ(list.builds(), 2);
  ASSERT_EQ(list.pairs().size(), 3u);
  EXPECT_EQ(index_of(list, 1, 2), 2u);
  EXPECT_EQ(list.springs()[index_of(list, 0, 1)], Vec3(0, 1e-3, 0));
  EXPECT_EQ(list.springs()[index_of(list, 0, 2)], Vec3::Zero());
  EXPECT_EQ(list.surviving(), 1);
  // The touching mark came along: the contact opening after the rebuild is booked.
  s.x[1] = Vec3(2.05, 5, 5);
  nc = list.find_touching(s.x, s.d, hit.data());
  EXPECT_DOUBLE_EQ(list.open_contacts(hit.data(), nc, 2.0), 0.5 * 2.0 * 1e-6);
  EXPECT_EQ(list.surviving(), 0);
  // A pair that leaves the list (sphere 2 beyond the cutoff) takes nothing along.
  s.x[2] = Vec3(8, 5, 5);
  list.rebuild(s.box, s.x, 1.6);
  EXPECT_EQ(index_of(list, 1, 2), (size_t)-1);
}
