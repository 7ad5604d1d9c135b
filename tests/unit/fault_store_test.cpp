// The fault memory on a real file system, in a temporary directory: atomic
// saves survive SIGKILL at any moment, a bad file is moved aside, a full disk
// leaves the last good file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "brake/diagnostics/fault_store.hpp"
#include "brake/diagnostics/fault_writer.hpp"

namespace bd = brake::diagnostics;
namespace fs = std::filesystem;

namespace {

class FaultStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/fault-store-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file() const { return dir_ + "/" + bd::FaultStore::kFileName; }

  static bd::FaultImage image(std::uint64_t sequence) {
    bd::FaultImage i;
    i.operation_cycle = 3;
    i.sequence = sequence;
    auto& r = i.records[static_cast<std::size_t>(sequence % brake::proto::kDtcCount)];
    r.occurrences = static_cast<std::uint32_t>(sequence);
    r.status = 0x2F;
    return i;
  }
  std::string dir_;
};

}  // namespace

TEST_F(FaultStoreTest, SavedIsLoadedExactlyAndNoTemporaryFileStays) {
  bd::FaultStore store(dir_);
  EXPECT_FALSE(store.load().found) << "no file yet: an empty memory, no problem";
  ASSERT_EQ(store.save(image(7)), 0);
  const auto loaded = bd::FaultStore(dir_).load();
  EXPECT_TRUE(loaded.found);
  EXPECT_EQ(loaded.problem, "");
  EXPECT_EQ(loaded.image, image(7));
  EXPECT_FALSE(fs::exists(file() + ".tmp"));
}

TEST_F(FaultStoreTest, ACorruptOrTruncatedFileIsMovedAsideAndTheMemoryStartsEmpty) {
  ASSERT_EQ(bd::FaultStore(dir_).save(image(9)), 0);
  fs::resize_file(file(), fs::file_size(file()) - 100);
  bd::FaultStore store(dir_);
  const auto loaded = store.load();
  EXPECT_NE(loaded.problem.find("truncated"), std::string::npos) << loaded.problem;
  EXPECT_EQ(loaded.image, bd::FaultImage{});
  EXPECT_TRUE(fs::exists(file() + ".rejected"));
  EXPECT_FALSE(fs::exists(file()));
  ASSERT_EQ(store.save(image(10)), 0);
  EXPECT_EQ(bd::FaultStore(dir_).load().image, image(10));

  std::ofstream(file(), std::ios::trunc) << "not a fault memory at all, but long enough to hold a header";
  EXPECT_EQ(bd::FaultStore(dir_).load().problem, "not a fault memory file");
}

TEST_F(FaultStoreTest, AFullDiskFailsTheSaveWithEnospcAndKeepsTheLastGoodFile) {
  bd::FaultStore store(dir_);
  ASSERT_EQ(store.save(image(1)), 0);
  // The temporary file on a device that is always full: the kernel's ENOSPC.
  fs::create_symlink("/dev/full", file() + ".tmp");
  EXPECT_EQ(store.save(image(2)), ENOSPC);
  EXPECT_EQ(bd::FaultStore(dir_).load().image, image(1));
  EXPECT_EQ(store.save(image(3)), 0) << "the failed temporary was removed: the next save works";
  EXPECT_EQ(bd::FaultStore(dir_).load().image, image(3));
}

TEST_F(FaultStoreTest, KilledWithSigkillDuringSavesTheFileIsTheLastOrTheOneBeing) {
  std::mt19937 random(42);
  std::uint64_t acknowledged = 0;
  for (int run = 0; run < 25; ++run) {
    int acks[2];
    ASSERT_EQ(pipe(acks), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(acks[0]);
      bd::FaultStore store(dir_);
      for (std::uint64_t s = acknowledged + 1;; ++s) {
        if (store.save(image(s)) != 0) _exit(3);
        if (write(acks[1], &s, sizeof s) != sizeof s) _exit(4);
      }
    }
    close(acks[1]);
    // Killed at a random moment after its first save, which it waits for: each
    // run saves, however slow the machine.
    std::uint64_t s;
    const bool saved = read(acks[0], &s, sizeof s) == sizeof s;
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 20000)(random)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(saved && WIFSIGNALED(status)) << "the writer failed on its own: " << WEXITSTATUS(status);
    acknowledged = s;
    while (read(acks[0], &s, sizeof s) == sizeof s) acknowledged = s;
    close(acks[0]);
    const auto loaded = bd::FaultStore(dir_).load();
    ASSERT_EQ(loaded.problem, "") << "run " << run;
    ASSERT_TRUE(loaded.found);
    // At most the save under way when it died is lost or already there.
    EXPECT_GE(loaded.image.sequence, acknowledged) << "run " << run;
    EXPECT_LE(loaded.image.sequence, acknowledged + 1) << "run " << run;
    EXPECT_EQ(loaded.image, image(loaded.image.sequence));
    acknowledged = loaded.image.sequence;
  }
  EXPECT_GE(acknowledged, 25u) << "every run saved at least once";
}

TEST_F(FaultStoreTest, AFailedSaveIsRetriedWithoutAnotherChange) {
  const auto missing = dir_ + "/not-yet";
  bd::FaultStore store(missing);
  bd::FaultWriter writer(store, std::chrono::milliseconds(50));
  writer.publish(image(7));  // the only change there will be
  for (int i = 0; i < 100 && writer.last_error() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(writer.last_error(), ENOENT) << "no directory: the save fails";
  EXPECT_EQ(writer.saves(), 0u);
  fs::create_directory(missing);  // space again
  for (int i = 0; i < 250 && writer.saves() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(writer.saves(), 1u);
  EXPECT_EQ(writer.last_error(), 0);
  EXPECT_EQ(bd::FaultStore(missing).load().image, image(7));
}

TEST_F(FaultStoreTest, TheWriterSavesTheNewestImageAndOnceMoreWhenItStops) {
  bd::FaultStore store(dir_);
  {
    bd::FaultWriter writer(store, std::chrono::milliseconds(200));
    for (std::uint64_t s = 1; s <= 50; ++s) writer.publish(image(s));  // faster than it may save
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_GE(writer.saves(), 1u);
    EXPECT_EQ(bd::FaultStore(dir_).load().image, image(50)) << "the newest, not a queue of old ones";
    writer.publish(image(51));
  }
  EXPECT_EQ(bd::FaultStore(dir_).load().image, image(51)) << "saved at stop, inside the minimum interval";
}
