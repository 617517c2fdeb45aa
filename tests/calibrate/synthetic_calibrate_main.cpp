// TEST-ONLY driver: the entrain-calibrate command line with the synthetic runner, for the
// command-level tests (resume after a kill, shards + merge, mpirun -n 2).
//   ENTRAIN_SYNTHETIC_KILL_AFTER=N  the process kills itself (SIGKILL) when N cases have run
//   ENTRAIN_SYNTHETIC_SLEEP_MS=M    each case sleeps M ms
#include <csignal>
#include <cstdlib>
#include <mutex>

#include "calibrate/core/cli.hpp"
#include "tests/calibrate/synthetic_runner.hpp"

namespace {

class KillingRunner final : public entrain::cal::CaseRunner {
 public:
  KillingRunner(int kill_after, int sleep_ms) : kill_after_(kill_after) { inner_.sleep_ms = sleep_ms; }
  std::string name() const override { return inner_.name(); }
  entrain::cal::CaseResult run(const entrain::cal::CaseSpec& c, const entrain::cal::Campaign& camp,
                               const entrain::cal::CaseProgressFn& p) override {
    {
      std::lock_guard<std::mutex> lk(mu_);
      // Kill before running case N+1: N cases have been saved (their save precedes the next run).
      if (kill_after_ >= 0 && started_ >= kill_after_) std::raise(SIGKILL);
      ++started_;
    }
    return inner_.run(c, camp, p);
  }

 private:
  entrain::cal::testing::SyntheticTestRunner inner_;
  int kill_after_;
  int started_ = 0;
  std::mutex mu_;
};

}  // namespace

int main(int argc, char** argv) {
  const char* k = std::getenv("ENTRAIN_SYNTHETIC_KILL_AFTER");
  const char* s = std::getenv("ENTRAIN_SYNTHETIC_SLEEP_MS");
  const int kill_after = k ? std::atoi(k) : -1;
  const int sleep_ms = s ? std::atoi(s) : 0;
  return entrain::cal::cli_main(
      argc, argv,
      [=](const entrain::cal::Campaign&, const entrain::cal::RunnerContext&) -> std::unique_ptr<entrain::cal::CaseRunner> {
        return std::make_unique<KillingRunner>(kill_after, sleep_ms);
      },
      "entrain-calibrate-synthetic");
}
