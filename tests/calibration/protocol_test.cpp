// The comparison protocol (calibration/protocol.hpp) on threads: every (case, method) solve is its
// own task, so two and three threads give one thread's identified errors, test metrics and
// iteration counts bit for bit — for a stochastic identifier too (its seed is per solve).
#include "calibration/protocol.hpp"
#include "calibration/scenario.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <string>

using namespace smoothsim::calibration;

TEST_CASE("protocol: threads give one thread's results bit for bit", "[calibration][protocol]") {
  ScenarioOptions so;
  so.num_poses = 400;
  const PaperScenario s = makeScenario(so);
  ProtocolOptions p;
  p.cases = 3;
  p.methods = {LmOptions{}, IpsoOptions{}, CilmOptions{}};
  const ComparisonResult one = runComparison(s.trackerNominal(), s.measurements, p);
  for (const int threads : {2, 3}) {
    INFO(threads << " threads");
    ProtocolOptions pt = p;
    pt.threads = threads;
    std::atomic<int> reports{0};
    pt.progress = [&](int, const std::string&, const Summary&) { reports.fetch_add(1); };
    const ComparisonResult many = runComparison(s.trackerNominal(), s.measurements, pt);
    CHECK(reports.load() == 9);
    REQUIRE(many.cases.size() == one.cases.size());
    for (std::size_t c = 0; c < one.cases.size(); ++c) {
      CHECK(many.cases[c].train_indices == one.cases[c].train_indices);
      CHECK(many.cases[c].before.rmse_m == one.cases[c].before.rmse_m);
      REQUIRE(many.cases[c].methods.size() == 3);
      for (std::size_t m = 0; m < 3; ++m) {
        const CaseResult::Method& a = one.cases[c].methods[m];
        const CaseResult::Method& b = many.cases[c].methods[m];
        INFO("case " << c << " method " << a.summary.method);
        CHECK(b.summary.method == a.summary.method);
        CHECK((b.x.array() == a.x.array()).all());
        CHECK(b.test.rmse_m == a.test.rmse_m);
        CHECK(b.summary.iterations == a.summary.iterations);
      }
    }
    for (std::size_t m = 0; m < 3; ++m) {
      CHECK(many.methods[m].rmse_m.mean == one.methods[m].rmse_m.mean);
      CHECK(many.methods[m].rmse_m.std == one.methods[m].rmse_m.std);
    }
  }
  // The stochastic identifier really differs between cases (the comparison is not of constants).
  CHECK(one.cases[0].methods[1].test.rmse_m != one.cases[1].methods[1].test.rmse_m);
  ProtocolOptions bad = p;
  bad.threads = 0;
  CHECK_THROWS_WITH(runComparison(s.trackerNominal(), s.measurements, bad),
                    Catch::Contains("ProtocolOptions.threads"));
}
