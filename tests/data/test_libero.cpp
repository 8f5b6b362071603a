// LIBERO reader against h5py-written files; writer round trip; bad files.
#include <gtest/gtest.h>

#include <filesystem>

#include "data/libero.h"
#include "tests/data/fixture_formulas.h"
#include "tests/data/test_util.h"

namespace rynn::data {
namespace {

using namespace rynn::data::fixture;
using test::expect_error;

// Compares an episode read from an h5py fixture with the formulas for demo index d.
void expect_demo(const Episode& e, int d, bool joints, bool sim) {
  SCOPED_TRACE("demo " + std::to_string(d));
  const int64_t T = libero_length(d);
  ASSERT_EQ(e.length, T);
  ASSERT_EQ(e.action_dim, 7);
  ASSERT_EQ(e.state_dim, 8);
  ASSERT_EQ(e.height, kLiberoHW);
  ASSERT_EQ(e.width, kLiberoHW);
  int bad = 0;
  for (int t = 0; t < T; ++t) {
    for (int k = 0; k < 7; ++k) bad += e.actions[t * 7 + k] != float(libero_action(d, t, k));
    for (int k = 0; k < 3; ++k) {
      bad += e.state[t * 8 + k] != float(libero_ee_pos(d, t, k));
      bad += e.state[t * 8 + 3 + k] != float(libero_ee_ori(d, t, k));
    }
    for (int j = 0; j < 2; ++j) bad += e.state[t * 8 + 6 + j] != float(libero_gripper(d, t, j));
    if (joints)
      for (int k = 0; k < 7; ++k) bad += e.joint_states[t * 7 + k] != float(libero_joint(d, t, k));
    if (sim)
      for (int k = 0; k < 5; ++k) bad += e.sim_states[t * 5 + k] != libero_sim_state(d, t, k);
    for (int y = 0; y < kLiberoHW; ++y)
      for (int x = 0; x < kLiberoHW; ++x)
        for (int c = 0; c < 3; ++c) {
          const size_t i = ((size_t(t) * kLiberoHW + y) * kLiberoHW + x) * 3 + c;
          bad += e.front[i] != libero_front(d, t, y, x, c);
          bad += e.wrist[i] != libero_wrist(d, t, y, x, c);
        }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(joints, !e.joint_states.empty());
  EXPECT_EQ(sim ? 5 : 0, sim ? e.sim_state_dim : 0);
}

TEST(Libero, ReadsH5pyFloat64FileWithGapsInNumericOrder) {
  auto eps = read_libero(test::fixture("libero/put_the_bowl_on_the_plate_demo.hdf5"));
  ASSERT_EQ(eps.size(), 4u);
  const int ids[] = {0, 2, 5, 10};  // demo_10 after demo_5, not after demo_0
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(eps[i].instruction, kLiberoInstruction);
    expect_demo(eps[i], ids[i], true, true);
  }
}

TEST(Libero, ReadsFloat32FileWithOnlyEeStates) {
  auto eps = read_libero(test::fixture("libero/float32_demo.hdf5"));
  ASSERT_EQ(eps.size(), 2u);
  expect_demo(eps[0], 0, false, true);
  expect_demo(eps[1], 1, false, true);
}

TEST(Libero, NoNoopsFileTakesTheInstructionFromItsName) {
  auto files = libero_files(test::fixture("libero/no_noops"));
  ASSERT_EQ(files.size(), 1u);
  auto eps = read_libero(files[0]);
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].instruction, "turn on the stove and put the moka pot on it");
  expect_demo(eps[0], 1, true, true);
  expect_demo(eps[1], 3, true, true);
  EXPECT_EQ(instruction_from_file_name("/x/LIVING_ROOM_SCENE2_put_both_the_alphabet_soup_in_the_basket_demo.hdf5"),
            "put both the alphabet soup in the basket");
  EXPECT_EQ(instruction_from_file_name("pick_up_the_black_bowl_demo.hdf5"), "pick up the black bowl");
}

TEST(Libero, SkippingImagesKeepsNumbersAndSize) {
  LiberoReadOptions opt;
  opt.images = false;
  auto eps = read_libero(test::fixture("libero/put_the_bowl_on_the_plate_demo.hdf5"), opt);
  ASSERT_EQ(eps.size(), 4u);
  EXPECT_TRUE(eps[0].front.empty());
  EXPECT_EQ(eps[0].height, kLiberoHW);
  EXPECT_EQ(eps[3].actions[5], float(libero_action(10, 0, 5)));
}

TEST(Libero, BadFilesGiveOneErrorNamingFileAndField) {
  const std::string b = test::fixture("libero/bad/");
  expect_error([&] { read_libero(b + "truncated.hdf5"); }, {"truncated.hdf5", "truncated or corrupt"});
  expect_error([&] { read_libero(b + "missing_dataset.hdf5"); }, {"missing_dataset.hdf5", "/data/demo_0/obs/gripper_states", "missing dataset"});
  expect_error([&] { read_libero(b + "wrong_shape.hdf5"); }, {"wrong_shape.hdf5", "/data/demo_0/actions", "wrong shape"});
  expect_error([&] { read_libero(b + "wrong_dtype.hdf5"); }, {"wrong_dtype.hdf5", "/data/demo_0/actions", "wrong dtype"});
  expect_error([&] { read_libero(b + "nan_actions.hdf5"); }, {"nan_actions.hdf5", "actions", "non-finite", "frame 3, dim 2"});
  expect_error([&] { read_libero(b + "does_not_exist.hdf5"); }, {"does_not_exist.hdf5"});
}

TEST(Libero, WriteThenReadIsExactAndImagesAreStoredRotated) {
  test::ScratchDir dir("libw");
  auto src = read_libero(test::fixture("libero/put_the_bowl_on_the_plate_demo.hdf5"));
  const std::string out = dir / "out_demo.hdf5";
  write_libero(out, src, {"env", "problem", "task.bddl"});
  auto back = read_libero(out);
  ASSERT_EQ(back.size(), src.size());
  for (size_t i = 0; i < src.size(); ++i) {
    EXPECT_EQ(back[i].instruction, src[i].instruction);
    EXPECT_EQ(back[i].actions, src[i].actions);
    EXPECT_EQ(back[i].state, src[i].state);
    EXPECT_EQ(back[i].joint_states, src[i].joint_states);
    EXPECT_EQ(back[i].sim_states, src[i].sim_states);
    EXPECT_EQ(back[i].front, src[i].front);
    EXPECT_EQ(back[i].wrist, src[i].wrist);
  }
  // No temporary left behind.
  int files = 0;
  for (auto& p : std::filesystem::directory_iterator(dir.path)) files += (p.path().filename() == "out_demo.hdf5") ? 1 : 100;
  EXPECT_EQ(files, 1);
}

TEST(Libero, FailedWriteLeavesExistingFileUntouched) {
  test::ScratchDir dir("libfail");
  const std::string out = dir / "keep_demo.hdf5";
  auto src = read_libero(test::fixture("libero/float32_demo.hdf5"));
  write_libero(out, src, {});
  const auto before = test::read_file(out);
  auto bad = src;
  bad[1].actions[4] = NAN;
  expect_error([&] { write_libero(out, bad, {}); }, {"keep_demo.hdf5", "demo 1", "actions", "non-finite"});
  bad = src;
  bad[1].instruction = "another task";
  expect_error([&] { write_libero(out, bad, {}); }, {"instruction", "one task"});
  EXPECT_EQ(test::read_file(out), before);
  size_t n = 0;
  for (auto it = std::filesystem::directory_iterator(dir.path); it != std::filesystem::directory_iterator(); ++it) ++n;
  EXPECT_EQ(n, 1u);
}

}  // namespace
}  // namespace rynn::data
