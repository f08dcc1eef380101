// The loader: deterministic batches whatever the worker count, resumable positions, rank shares.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "interacttraj/core/error.h"
#include "interacttraj/tensor/loader.h"
#include "test_util/paths.h"
#include "test_util/synthetic_windows.h"

namespace itraj::tensor {
namespace {

std::shared_ptr<WindowDataset> make_dataset(const std::string& tag) {
  const std::string dir = test::make_temp_dir(tag);
  test::write_synthetic_shard(dir + "/a.h5", 10, 1);
  test::write_synthetic_shard(dir + "/b.h5", 7, 2);
  return std::make_shared<WindowDataset>(std::vector<std::string>{dir + "/a.h5", dir + "/b.h5"}, SampleOptions{},
                                         codes::CodeOptions{});
}

std::vector<std::string> ids_of(Loader& l, int batches) {
  std::vector<std::string> out;
  for (int i = 0; i < batches; ++i) {
    const Batch b = l.next();
    out.insert(out.end(), b.scenario_ids.begin(), b.scenario_ids.end());
  }
  return out;
}

TEST(Loader, SameBatchesWhateverTheWorkersAndAcrossEpochs) {
  const auto ds = make_dataset("loader_det");
  EXPECT_EQ(ds->size(), 17);
  LoaderOptions o;
  o.batch_size = 4;
  o.workers = 1;
  o.seed = 3;
  Loader one(ds, o);
  EXPECT_EQ(one.batches_per_epoch(), 4);
  o.workers = 3;
  o.prefetch_batches = 2;
  Loader three(ds, o);
  const auto a = ids_of(one, 10), b = ids_of(three, 10);
  EXPECT_EQ(a, b);
  // An epoch covers 16 distinct windows; the next epoch is another order.
  const std::set<std::string> first(a.begin(), a.begin() + 16);
  EXPECT_EQ(first.size(), 16u);
  EXPECT_NE(std::vector<std::string>(a.begin(), a.begin() + 8),
            std::vector<std::string>(a.begin() + 16, a.begin() + 24));
  EXPECT_EQ(one.position(), (LoaderPosition{2, 2}));
  o.seed = 4;
  Loader other_seed(ds, o);
  EXPECT_NE(ids_of(other_seed, 4), std::vector<std::string>(a.begin(), a.begin() + 16));
}

TEST(Loader, StartingAtAPositionContinuesTheSameSequence) {
  const auto ds = make_dataset("loader_resume");
  LoaderOptions o;
  o.batch_size = 3;
  Loader full(ds, o);
  const auto all = ids_of(full, 9);
  Loader resumed(ds, o, LoaderPosition{1, 2});  // 5 batches per epoch -> the 8th batch
  const auto rest = ids_of(resumed, 2);
  EXPECT_EQ(rest, std::vector<std::string>(all.begin() + 21, all.end()));
}

TEST(Loader, RanksShareEachGlobalBatchAndCoverTheSingleProcessEpoch) {
  const auto ds = make_dataset("loader_ranks");
  LoaderOptions single;
  single.batch_size = 4;
  LoaderOptions r0 = single, r1 = single;
  r0.batch_size = r1.batch_size = 2;
  r0.world_size = r1.world_size = 2;
  r1.rank = 1;
  Loader s(ds, single), a(ds, r0), b(ds, r1);
  for (int k = 0; k < 4; ++k) {
    const auto whole = s.batch_indices({0, k});
    auto part = a.batch_indices({0, k});
    const auto other = b.batch_indices({0, k});
    part.insert(part.end(), other.begin(), other.end());
    EXPECT_EQ(part, whole) << "global batch " << k;
  }
}

TEST(Loader, BadShardIsAnErrorOrSkippedAndListed) {
  const std::string dir = test::make_temp_dir("loader_bad");
  test::write_synthetic_shard(dir + "/good.h5", 5, 1);
  {
    std::FILE* f = std::fopen((dir + "/bad.h5").c_str(), "wb");
    std::fputs("not an hdf5 file", f);
    std::fclose(f);
  }
  const std::vector<std::string> shards = {dir + "/bad.h5", dir + "/good.h5"};
  try {
    WindowDataset ds(shards, SampleOptions{}, codes::CodeOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h5"), std::string::npos) << e.what();
  }
  WindowDataset ds(shards, SampleOptions{}, codes::CodeOptions{}, /*skip_bad_shards=*/true);
  EXPECT_EQ(ds.size(), 5);
  ASSERT_EQ(ds.skipped_shards().size(), 1u);
  EXPECT_EQ(ds.skipped_shards()[0].file, dir + "/bad.h5");
}

TEST(Loader, TooFewWindowsForABatchIsAnError) {
  const std::string dir = test::make_temp_dir("loader_small");
  test::write_synthetic_shard(dir + "/a.h5", 3, 1);
  auto ds =
      std::make_shared<WindowDataset>(std::vector<std::string>{dir + "/a.h5"}, SampleOptions{}, codes::CodeOptions{});
  LoaderOptions o;
  o.batch_size = 4;
  EXPECT_THROW(Loader(ds, o), Error);
}

}  // namespace
}  // namespace itraj::tensor
