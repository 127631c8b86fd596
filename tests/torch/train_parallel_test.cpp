// Data-parallel training: a shard of a batch is exactly those rows of the
// whole batch, the shards' losses and gradients sum to the whole batch's,
// and end to end through `mofa train` on a folder of BVH clips:
// 2 workers x 4 windows follow 1 process x 8 windows (losses and weights),
// an interrupted 2-worker run resumes to the same losses with 2 workers or
// with 1, a killed worker stops the run with its rank named and the last
// checkpoint whole, and bad rendezvous addresses are clear errors.
#include <ATen/CPUGeneratorImpl.h>
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "bvh/bvh.h"
#include "clip/contacts.h"
#include "model/trained_model.h"
#include "mofa_cli.h"
#include "train/batch.h"
#include "train/checkpoint.h"
#include "train/loss_log.h"
#include "train/trainer.h"
#include "train_fixtures.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

TrainData tiny_data(int clips) {
  TrainData data;
  std::string error;
  EXPECT_TRUE(build_train_data(test::tiny_corpus(clips), TrainDataOptions{}, &data, &error)) << error;
  return data;
}

TEST(TrainShard, ShardsAreTheRowsOfTheWholeBatch) {
  const TrainData data = tiny_data(12);
  TrainConfig config = test::tiny_train_config();
  config.batch = 7;
  BatchSampler sampler(data, config, 3);
  const std::vector<SampleSpec> specs = sampler.next_specs(0, 100);
  at::Generator g = at::detail::createCPUGenerator(11);
  const Batch whole = assemble_batch(data, specs, g, true);
  for (int world : {2, 3}) {
    std::vector<Batch> shards;
    for (int r = 0; r < world; ++r) {
      at::Generator gr = at::detail::createCPUGenerator(11);
      shards.push_back(assemble_batch(data, specs, gr, true, Shard{r, world}));
    }
    auto rows = [&](auto field) {
      std::vector<torch::Tensor> parts;
      for (const Batch& s : shards) parts.push_back(field(s));
      return torch::cat(parts);
    };
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.x0; }), whole.x0)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.noise; }), whole.noise)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.keys; }), whole.keys)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.traj_mask; }), whole.traj_mask)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.t; }), whole.t)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.valid; }), whole.valid)) << world;
    EXPECT_TRUE(torch::equal(rows([](const Batch& b) { return b.foot_contact; }), whole.foot_contact))
        << world;
    EXPECT_EQ(shards[0].size() + shards[1].size() + (world == 3 ? shards[2].size() : 0), whole.size());
  }
}

TEST(TrainShard, ShardLossesAndGradientsSumToTheWholeBatchs) {
  torch::set_num_threads(1);
  const TrainData data = tiny_data(12);
  ModelConfig mc = test::tiny_model_config();
  mc.dropout = 0.0f;
  TrainConfig config = test::tiny_train_config();
  // Every term, the FK ones and the contact head's included.
  config.weights.foot = config.weights.contact = 1.0f;
  config.weights.gpos = config.weights.gvel = 0.01f;
  mc.contact_joints = static_cast<int>(contact_channel_joints(data.skeleton).size());
  ASSERT_GT(mc.contact_joints, 0);
  Trainer trainer(mc, config, data.skeleton, data.stats);
  BatchSampler sampler(data, config, 5);
  const Batch whole = sampler.next(0, 100, true);
  const LossContext& ctx = trainer.loss_context();
  auto grads_of = [&](const Batch& b, const torch::Tensor& counts, LossTerms* terms) {
    trainer.model()->zero_grad();
    *terms = compute_losses(trainer.model()->forward(trainer.model_input(b)), b, ctx, counts);
    terms->total.backward();
    std::vector<torch::Tensor> g;
    for (const auto& p : trainer.model()->parameters())
      g.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
    return g;
  };
  LossTerms whole_terms;
  const std::vector<torch::Tensor> whole_grads = grads_of(whole, {}, &whole_terms);
  for (const torch::Tensor* t :
       {&whole_terms.foot, &whole_terms.gpos, &whole_terms.gvel, &whole_terms.contact})
    ASSERT_GT(t->item<double>(), 0.0);

  const Shard shards[] = {{0, 3}, {1, 3}, {2, 3}};
  torch::Tensor counts = torch::zeros_like(loss_counts(whole, ctx));
  for (const Shard& s : shards) counts += loss_counts(shard_rows(whole, s), ctx);
  EXPECT_TRUE(torch::equal(counts, loss_counts(whole, ctx)));
  std::vector<torch::Tensor> sum(whole_grads.size());
  LossValues total;
  for (const Shard& s : shards) {
    LossTerms terms;
    const std::vector<torch::Tensor> g = grads_of(shard_rows(whole, s), counts, &terms);
    for (size_t i = 0; i < g.size(); ++i) sum[i] = sum[i].defined() ? sum[i] + g[i] : g[i];
    total += loss_values(terms);
  }
  const LossValues w = loss_values(whole_terms);
  for (int i = 0; i < kLossTerms; ++i)
    EXPECT_NEAR(total.at(i), w.at(i), 1e-5 * std::abs(w.at(i))) << kLossTermNames[i];
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < sum.size(); ++i) {
    worst = std::max(worst, (sum[i] - whole_grads[i]).abs().max().item<double>());
    scale = std::max(scale, whole_grads[i].abs().max().item<double>());
  }
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(worst, 1e-5 * scale);
}

// `mofa train` end to end on BVH files of the tiny corpus.
class ParallelTrainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mofa_ = test::mofa_binary();
    if (!fs::exists(mofa_)) GTEST_SKIP() << "no mofa binary at " << mofa_;
    dir_ = fs::temp_directory_path() / ("mofa_parallel_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "data");
    const Corpus corpus = test::tiny_corpus(14, 80, 200);
    std::string error;
    for (size_t i = 0; i < corpus.clips.size(); ++i) {
      ASSERT_TRUE(write_bvh_file((dir_ / "data" / ("clip_" + std::to_string(i) + ".bvh")).string(),
                                 corpus.clips[i], &error))
          << error;
    }
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  // The run's flags: 8 windows a step, no dropout (the workers' dropout
  // masks differ by design), validation every 5 steps, the default lr (at
  // 10x it this tiny corpus is chaotic: rounding differences grow 10x every
  // 5 steps, in one process as in two).
  std::string train_args(const std::string& run, int steps) const {
    return "train --root " + out("data") + " --no-cache --steps " + std::to_string(steps) +
           " --batch 8 --dropout 0 --val-every 5 --val-windows 16 --log-every 5 --out " + out(run);
  }
  test::CliRun mofa(const std::string& args) const { return test::run_mofa(mofa_, args); }
  // Starts mofa with its output in `log`; returns its pid.
  pid_t start(const std::string& args, const std::string& log) const {
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1), ::dup2(fd, 2);
      ::execl("/bin/sh", "sh", "-c", ("exec '" + mofa_.string() + "' " + args).c_str(), nullptr);
      ::_exit(127);
    }
    return pid;
  }
  static std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static std::vector<LossRow> rows(const std::string& run_dir) {
    std::vector<LossRow> out;
    std::istringstream in(read_text(run_dir + "/losses.csv"));
    std::string line;
    LossRow row;
    while (std::getline(in, line)) {
      if (parse_loss_csv_line(line, &row)) out.push_back(row);
    }
    return out;
  }
  // The run's summary: its last line that is a JSON object.
  static nlohmann::json last_json_line(const std::string& text) {
    std::istringstream in(text);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty() && line[0] == '{') last = line;
    }
    return nlohmann::json::parse(last, nullptr, false);
  }
  // Waits (up to `seconds`) until `pred` holds.
  template <class F>
  static bool wait_for(F pred, double seconds) {
    const auto end = clock_type::now() + std::chrono::duration<double>(seconds);
    while (clock_type::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return pred();
  }
  static std::vector<torch::Tensor> weights(const std::string& model_path) {
    TrainedModel m;
    std::string error;
    EXPECT_TRUE(load_trained_model(model_path, &m, &error)) << error;
    std::vector<torch::Tensor> w;
    if (m.model) {
      for (const auto& p : m.model->parameters()) w.push_back(p.detach().clone());
    }
    return w;
  }
  static double max_diff(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
    EXPECT_EQ(a.size(), b.size());
    double d = 0.0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      d = std::max(d, (a[i] - b[i]).abs().max().item<double>());
    return d;
  }
  // Every validation row of `run` at a step `reference` also has matches it.
  static void expect_same_val(const std::string& run, const std::string& reference, int min_common) {
    const std::vector<LossRow> a = rows(run), b = rows(reference);
    int common = 0;
    for (const LossRow& x : a) {
      for (const LossRow& y : b) {
        if (x.step != y.step) continue;
        ++common;
        EXPECT_NEAR(x.val.total, y.val.total, 1e-4 * y.val.total) << run << " step " << x.step;
        EXPECT_NEAR(x.val.rot, y.val.rot, 1e-4 * y.val.rot) << run << " step " << x.step;
      }
    }
    EXPECT_GE(common, min_common) << run;
  }

  fs::path mofa_, dir_;
};

TEST_F(ParallelTrainTest, TwoWorkersMatchOneProcess) {
  auto [s1, o1] = mofa(train_args("one", 20) + " --threads 1");
  ASSERT_EQ(s1, 0) << o1;
  auto [s2, o2] = mofa(train_args("two", 20) + " --nproc 2");
  ASSERT_EQ(s2, 0) << o2;
  EXPECT_NE(o2.find("2 workers x 1 thread"), std::string::npos) << o2;
  // Losses, train and validation, at every row (steps 5, 10, 15, 20).
  const std::vector<LossRow> a = rows(out("one")), b = rows(out("two"));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].step, b[i].step);
    EXPECT_NEAR(a[i].train.total, b[i].train.total, 1e-4 * a[i].train.total) << a[i].step;
    EXPECT_NEAR(a[i].val.total, b[i].val.total, 1e-4 * a[i].val.total) << a[i].step;
  }
  EXPECT_LT(a.back().val.total, a.front().val.total);  // it trained
  // Weights: the difference is rounding, far below what 20 steps moved them.
  auto [s0, o0] =
      mofa("train --root " + out("data") +
           " --no-cache --steps 1 --batch 8 --dropout 0 --lr 1e-12 --threads 1 --out " + out("start"));
  ASSERT_EQ(s0, 0) << o0;
  const auto w1 = weights(out("one/model.mofa")), w2 = weights(out("two/model.mofa"));
  const double moved = max_diff(w1, weights(out("start/model.mofa")));
  const double diff = max_diff(w1, w2);
  std::printf("weights: moved up to %.3g in 20 steps; 1 vs 2 workers differ by up to %.3g\n", moved, diff);
  EXPECT_GT(moved, 1e-4);
  EXPECT_LT(diff, 1e-2 * moved);
}

TEST_F(ParallelTrainTest, InterruptedTwoWorkerRunResumesToTheSameLossesWithAnyN) {
  auto [s1, o1] = mofa(train_args("straight", 40) + " --threads 1");
  ASSERT_EQ(s1, 0) << o1;

  const std::string log = out("interrupted.log");
  const pid_t pid = start(train_args("cut", 40) + " --nproc 2", log);
  ASSERT_TRUE(wait_for([&] { return rows(out("cut")).size() >= 1; }, 120)) << read_text(log);
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << read_text(log);
  const std::string text = read_text(log);
  ASSERT_NE(text.find("interrupted (SIGINT)"), std::string::npos) << text;
  const int64_t cut_at = rows(out("cut")).back().step;
  ASSERT_LT(cut_at, 40) << "the run ended before the signal; nothing was resumed";
  fs::copy(out("cut"), out("cut_one"), fs::copy_options::recursive);

  auto [s2, o2] =
      mofa("train --out " + out("cut") + " --resume --nproc 2 --root " + out("data") + " --no-cache");
  ASSERT_EQ(s2, 0) << o2;
  EXPECT_NE(o2.find("resumed at step " + std::to_string(cut_at)), std::string::npos) << o2;
  auto [s3, o3] =
      mofa("train --out " + out("cut_one") + " --resume --threads 1 --root " + out("data") + " --no-cache");
  ASSERT_EQ(s3, 0) << o3;
  expect_same_val(out("cut"), out("straight"), 8);
  expect_same_val(out("cut_one"), out("straight"), 8);
  const auto w = weights(out("straight/model.mofa"));
  EXPECT_LT(max_diff(weights(out("cut/model.mofa")), w), 1e-5);
  EXPECT_LT(max_diff(weights(out("cut_one/model.mofa")), w), 1e-5);
}

// An hours budget spent before its plan's steps (the process stopped for
// longer than the budget, as a busy machine would) ends the run early;
// --resume --hours gives it more time and it finishes the same plan. A
// steps run refuses --hours.
TEST_F(ParallelTrainTest, ResumeWithMoreHoursFinishesASpentPlan) {
  const std::string base =
      "train --root " + out("data") +
      " --no-cache --batch 8 --dropout 0 --val-every 5 --val-windows 16 --threads 1 --out ";
  const std::string log = out("spent.log");
  const pid_t pid = start(base + out("spent") + " --hours 0.003", log);  // 10.8 s
  ASSERT_TRUE(wait_for([&] { return read_text(log).find("plan: ") != std::string::npos; }, 120))
      << read_text(log);
  ::kill(pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(12));
  ::kill(pid, SIGCONT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  const std::string text = read_text(log);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << text;
  const size_t at = text.find("plan: ");
  const long long planned = std::stoll(text.substr(at + 6));
  const nlohmann::json first = last_json_line(text);
  ASSERT_EQ(first["stopped"], "hours budget spent") << text;
  ASSERT_LT(first["step"].get<long long>(), planned);

  auto [s2, o2] = mofa(base + out("spent") + " --resume --hours 0.05");
  ASSERT_EQ(s2, 0) << o2;
  const nlohmann::json second = last_json_line(o2);
  EXPECT_EQ(second["stopped"], "plan done") << o2;
  EXPECT_EQ(second["step"].get<long long>(), planned) << o2;
  EXPECT_EQ(second["total_steps"].get<long long>(), planned) << o2;

  auto [s3, o3] = mofa(train_args("steps", 5));
  ASSERT_EQ(s3, 0) << o3;
  auto [s4, o4] =
      mofa("train --root " + out("data") + " --no-cache --out " + out("steps") + " --resume --hours 1");
  EXPECT_NE(s4, 0);
  EXPECT_NE(o4.find("--hours extends an hours plan"), std::string::npos) << o4;
}

TEST_F(ParallelTrainTest, AKilledWorkerStopsTheRunNamingItsRank) {
  for (int victim : {1, 0}) {
    SCOPED_TRACE("kill -9 rank " + std::to_string(victim));
    const std::string run = "killed" + std::to_string(victim), log = out(run + ".log");
    // Checkpoints every 0.6 s, so one is likely being written when the kill lands.
    const pid_t pid = start(train_args(run, 100000) + " --nproc 2 --checkpoint-minutes 0.01", log);
    std::vector<int> pids;
    ASSERT_TRUE(wait_for(
        [&] {
          std::istringstream in(read_text(log));
          std::string line;
          while (std::getline(in, line)) {
            const size_t at = line.find("workers, pids ");
            if (at == std::string::npos) continue;
            std::istringstream p(line.substr(at + 14));
            int x;
            pids.clear();
            while (p >> x) pids.push_back(x);
            return pids.size() == 2 && fs::exists(out(run + "/checkpoint.pt"));
          }
          return false;
        },
        120))
        << read_text(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ::kill(pids[victim], SIGKILL);
    const auto killed_at = clock_type::now();
    int st = 0;
    ::waitpid(pid, &st, 0);
    const double seconds = std::chrono::duration<double>(clock_type::now() - killed_at).count();
    const std::string text = read_text(log);
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 1) << text;
    EXPECT_LT(seconds, 15.0) << text;
    EXPECT_NE(text.find("worker rank " + std::to_string(victim) + " (pid " + std::to_string(pids[victim]) +
                        ") was killed by signal 9"),
              std::string::npos)
        << text;
    CheckpointFile file;
    std::string error;
    EXPECT_TRUE(read_checkpoint(out(run + "/checkpoint.pt"), &file, &error)) << error;
    for (int p : pids) EXPECT_NE(::kill(p, 0), 0) << "worker " << p << " still running";
  }
}

TEST_F(ParallelTrainTest, BadRendezvousAddressesAreClearErrors) {
  const std::string base = train_args("bad", 5);
  auto [s1, o1] = mofa(base + " --rank 0 --world-size 2 --master 127.0.0.1:http");
  EXPECT_EQ(s1, 2) << o1;
  EXPECT_NE(o1.find("--master takes HOST:PORT"), std::string::npos) << o1;

  auto [s2, o2] = mofa(base + " --rank 1 --world-size 2 --master no-such-host.invalid:29500 --timeout 5");
  EXPECT_EQ(s2, 1) << o2;
  EXPECT_NE(o2.find("--master no-such-host.invalid:29500"), std::string::npos) << o2;

  // A port in use: rank 0 cannot serve the store there.
  const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(sock, 1), 0);
  socklen_t len = sizeof addr;
  ::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len);
  const std::string port = std::to_string(ntohs(addr.sin_port));
  auto t0 = clock_type::now();
  auto [s3, o3] = mofa(base + " --rank 0 --world-size 2 --master 127.0.0.1:" + port + " --timeout 5");
  EXPECT_EQ(s3, 1) << o3;
  EXPECT_NE(o3.find("rank 0 of 2: could not meet the other workers through --master 127.0.0.1:" + port),
            std::string::npos)
      << o3;
  EXPECT_LT(std::chrono::duration<double>(clock_type::now() - t0).count(), 30.0);
  ::close(sock);

  // Nobody serves the store: a timeout, not a hang.
  t0 = clock_type::now();
  auto [s4, o4] = mofa(base + " --rank 1 --world-size 2 --master 127.0.0.1:" + port + " --timeout 3");
  EXPECT_EQ(s4, 1) << o4;
  EXPECT_NE(o4.find("rank 1 of 2: could not meet the other workers"), std::string::npos) << o4;
  EXPECT_LT(std::chrono::duration<double>(clock_type::now() - t0).count(), 30.0);
}

}  // namespace
}  // namespace mofa
