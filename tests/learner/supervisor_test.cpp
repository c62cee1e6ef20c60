// The supervisor never retains a candidate that fails any limit, rolls back to the last
// accepted state, and moves the gain by the two rules; it refuses calls out of order and
// feedback or measures it cannot judge. Driven by a synthetic plant: the learner's API takes
// y and the measures, nothing else, so any simulator or rig can drive it.

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "gearilc/learner/supervisor.hpp"

using namespace gearilc;
using namespace gearilc::learner;

namespace {

constexpr std::size_t kN = 20001;
constexpr double kFs = 1e4;

// a synthetic rig: a 2 um, 350 Hz disturbance plus 4 um per kN of input (cancellable
// inside the 0.7 kN box)
struct SyntheticRig {
  std::vector<double> Respond(const std::vector<double>& u_kN) const {
    std::vector<double> y(kN);
    for (std::size_t k = 0; k < kN; ++k)
      y[k] = 2.0 * std::sin(2 * M_PI * 350.0 * k / kFs) + 4.0 * u_kN[k];
    return y;
  }
};

UpdateOperators Ops(learner::Options o = {}) { return UpdateOperators(o, kN, kFs, 0.25); }

}  // namespace

TEST_CASE("a candidate that fails any limit is never retained", "[learner][supervisor]") {
  const SyntheticRig rig;
  Supervisor sup(Ops());
  const TrialMeasures base{3.0, 30, 5.0};
  sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), base);
  // each trial the rig is made to fail one limit in turn; the retained input must not move
  const std::vector<TrialMeasures> failing = {
      {3.0 + 0.26, 30, 5.0},  // contact loss up by more than 0.25 pp
      {3.0, 34, 5.0},         // 4 more re-engagements
      {3.0, 30, 5.0 * 1.051},  // peak force above 1.05 x
  };
  double gamma = sup.gamma();
  for (const auto& m : failing) {
    const std::vector<double> before = sup.retained_input();
    const auto& exec = sup.Propose();
    const auto d = sup.Report(rig.Respond(exec), m);
    CHECK_FALSE(d.safe);
    CHECK_FALSE(d.retained);
    CHECK(d.failed.size() == 1);
    CHECK(sup.retained_input() == before);  // rolled back to the last accepted state
    CHECK(d.gamma_next == Approx(gamma * 0.5));
    gamma = d.gamma_next;
  }
  // the same candidate within every limit is accepted, and the gain grows (capped)
  const auto& exec = sup.Propose();
  const auto d = sup.Report(rig.Respond(exec), {3.0 + 0.25, 33, 5.0 * 1.05});
  CHECK(d.safe);
  CHECK(d.retained);
  CHECK(d.gamma_next == Approx(std::min(gamma * 1.25, 0.2)));
  CHECK(sup.retained_input() != std::vector<double>(kN, 0.0));
}

TEST_CASE("without rollback every candidate is kept and the unsafe ones are flagged", "[learner][supervisor]") {
  learner::Options o;
  o.rollback = false;
  const SyntheticRig rig;
  Supervisor sup(Ops(o));
  sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), {3.0, 30, 5.0});
  const auto& exec = sup.Propose();
  const auto d = sup.Report(rig.Respond(exec), {9.0, 60, 9.0});
  CHECK_FALSE(d.safe);
  CHECK(d.retained);
  CHECK(d.failed.size() == 3);
}

TEST_CASE("the no-rollback comparator judges a slow drift against the last safe trial", "[learner][supervisor]") {
  // one unsafe jump (1.0 -> 1.3 %, past the 0.25 pp limit), then a creep of 0.15 pp a trial:
  // each step is within the limit of the trial before, none within that of the last safe one
  const SyntheticRig rig;
  const double loss[] = {1.3, 1.45, 1.6, 1.75};
  for (bool last_safe : {true, false}) {
    learner::Options o;
    o.rollback = false;
    o.norollback_judge_last_safe = last_safe;
    Supervisor sup(Ops(o));
    sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), {1.0, 10, 5.0});
    std::vector<bool> safe;
    std::vector<double> gain;
    for (double l : loss) {
      const auto& exec = sup.Propose();
      const auto d = sup.Report(rig.Respond(exec), {l, 10, 5.0});
      CHECK(d.retained);  // no rollback either way
      safe.push_back(d.safe);
      gain.push_back(d.gamma_next);
    }
    INFO("judged against the last " << (last_safe ? "safe" : "kept") << " trial");
    if (last_safe) {
      CHECK(safe == std::vector<bool>{false, false, false, false});  // every one past 1.0 + 0.25
      CHECK(gain[1] == Approx(gain[0] * o.gamma_down));            // the gain falls on an unsafe trial
    } else {
      CHECK(safe == std::vector<bool>{false, true, true, true});  // the drift goes unseen
      CHECK(gain[1] == Approx(std::min(gain[0] * o.gamma_up, o.gamma_max)));  // and the gain keeps rising
    }
  }
}

TEST_CASE("driving the learner from another simulator: it suppresses the synthetic response", "[learner][example]") {
  // the whole plant-independent loop: propose, execute on the rig, report
  const SyntheticRig rig;
  learner::Options o;
  o.gamma0 = 0.2;
  o.gamma_max = 0.5;
  Supervisor sup(Ops(o));
  std::vector<double> y = rig.Respond(std::vector<double>(kN, 0.0));
  auto rms_in_plateau = [](const std::vector<double>& v) {
    double s = 0;
    for (std::size_t k = 4000; k <= 18000; ++k) s += v[k] * v[k];
    return std::sqrt(s / 14001);
  };
  const double rms0 = rms_in_plateau(y);
  sup.Start(y, {0.0, 0, 1.0});
  for (int j = 1; j <= 8; ++j) {
    const auto& exec = sup.Propose();
    REQUIRE(MaxAbs(exec) <= 0.7 + 1e-12);
    REQUIRE(MaxIncrement(exec) <= 0.2 + 1e-12);
    y = rig.Respond(exec);
    REQUIRE(sup.Report(y, {0.0, 0, 1.0}).retained);
  }
  CHECK(rms_in_plateau(y) < 0.5 * rms0);
}

TEST_CASE("a rollback restores u, y and the reference measures of the last accepted trial", "[learner][supervisor]") {
  const SyntheticRig rig;
  Supervisor sup(Ops());
  sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), {1.0, 10, 5.0});
  // trial 1 accepted with feedback y1 and measures m1
  const auto exec1 = sup.Propose();
  const auto y1 = rig.Respond(exec1);
  const TrialMeasures m1{1.0, 10, 5.0};
  REQUIRE(sup.Report(y1, m1).retained);
  const std::vector<double> u1 = sup.retained_input();
  // trial 2 rejected (peak force) with a different feedback and a tiny contact loss
  sup.Propose();
  std::vector<double> y2(kN, 7.0);
  const auto d2 = sup.Report(y2, {0.0, 0, 9.0});
  REQUIRE_FALSE(d2.retained);
  // the next proposal is made from (u1, y1) at the halved gain, computed here independently
  const auto& op = sup.operators();
  const auto expect = ExecutedInput(op, StoredCandidate(op, RawCandidate(op, u1, y1, d2.gamma_next)));
  CHECK(sup.Propose() == expect);
  // and it is judged against m1, not against the rejected trial: 1.2 % loss is within 1.0 + 0.25
  // (against the rejected trial's 0 % it would fail)
  CHECK(sup.Report(rig.Respond(sup.executed_input()), {1.2, 10, 5.0}).retained);
}

TEST_CASE("acceptance is judged against the last accepted trial, not the baseline", "[learner][supervisor]") {
  const SyntheticRig rig;
  Supervisor sup(Ops());
  sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), {3.0, 30, 5.0});  // the baseline
  sup.Propose();
  REQUIRE(sup.Report(rig.Respond(sup.executed_input()), {1.0, 10, 4.0}).retained);  // better: the new reference
  // 2 % loss is within the baseline's 3 + 0.25 but not within trial 1's 1 + 0.25
  sup.Propose();
  const auto d = sup.Report(rig.Respond(sup.executed_input()), {2.0, 10, 4.0});
  CHECK_FALSE(d.retained);
  CHECK(d.failed == std::vector<std::string>{"contact_loss"});
}

TEST_CASE("the gain schedule over a full sequence: x1.25 up to the cap, x0.5 on a rollback", "[learner][supervisor]") {
  const SyntheticRig rig;
  Options o;
  o.gamma0 = 0.05;
  o.gamma_max = 0.2;
  Supervisor sup(Ops(o));
  sup.Start(rig.Respond(std::vector<double>(kN, 0.0)), {0.0, 0, 5.0});
  const TrialMeasures ok{0.0, 0, 5.0}, bad{5.0, 0, 5.0};
  // accept, accept, accept, accept, reject, accept, reject, reject, accept
  const bool accept[] = {true, true, true, true, false, true, false, false, true};
  double g = 0.05;
  for (bool a : accept) {
    const auto& exec = sup.Propose();
    const auto d = sup.Report(rig.Respond(exec), a ? ok : bad);
    CHECK(d.gamma_used == Approx(g).epsilon(1e-15));
    g = a ? std::min(g * 1.25, 0.2) : g * 0.5;
    CHECK(d.gamma_next == Approx(g).epsilon(1e-15));
  }
  // the cap was reached (0.05 x 1.25^4 = 0.122, then x1.25 would pass 0.2 only later): check it holds
  Options fast = o;
  fast.gamma0 = 0.19;
  Supervisor s2(Ops(fast));
  s2.Start(rig.Respond(std::vector<double>(kN, 0.0)), ok);
  s2.Propose();
  CHECK(s2.Report(rig.Respond(s2.executed_input()), ok).gamma_next == 0.2);
}

namespace {

// what a call throws, as "kind: message": kind is logic (a std::logic_error that is not an
// invalid_argument), invalid (std::invalid_argument) or other; "none" when it returns
template <class F>
std::string Thrown(F&& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return std::string("invalid: ") + e.what();
  } catch (const std::logic_error& e) {
    return std::string("logic: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "none";
}

// two supervisors give the same decision and the same state
void CheckSame(const Decision& a, const Decision& b) {
  CHECK(a.trial == b.trial);
  CHECK(a.gamma_used == b.gamma_used);
  CHECK(a.safe == b.safe);
  CHECK(a.retained == b.retained);
  CHECK(a.failed == b.failed);
  CHECK(a.gamma_next == b.gamma_next);
}

}  // namespace

TEST_CASE("calls out of order throw std::logic_error and change nothing", "[learner][supervisor]") {
  const SyntheticRig rig;
  const std::vector<double> y0 = rig.Respond(std::vector<double>(kN, 0.0));
  const TrialMeasures m0{1.0, 10, 5.0};
  Supervisor sup(Ops());
  CHECK(Thrown([&] { sup.Propose(); }) == "logic: Supervisor::Propose: called before Start");
  CHECK(Thrown([&] { sup.Report(y0, m0); }) == "logic: Supervisor::Report: called before Start");
  sup.Start(y0, m0);
  const std::string no_proposal = "logic: Supervisor::Report: called before Propose (each Report judges the input of one Propose)";
  CHECK(Thrown([&] { sup.Report(y0, m0); }) == no_proposal);
  CHECK(sup.next_trial() == 1);
  // the refused calls left it as a fresh one: the same proposal and verdict, bit for bit
  Supervisor fresh(Ops());
  fresh.Start(y0, m0);
  const std::vector<double> exec = sup.Propose();
  CHECK(exec == fresh.Propose());
  const auto y1 = rig.Respond(exec);
  CheckSame(sup.Report(y1, m0), fresh.Report(y1, m0));
  CHECK(sup.retained_input() == fresh.retained_input());
  // one Report per Propose: a second one has no proposal to judge
  CHECK(Thrown([&] { sup.Report(y1, m0); }) == no_proposal);
  CHECK(sup.next_trial() == 2);
  // proposing twice proposes the same input; Start again starts over
  const std::vector<double> again = sup.Propose();
  CHECK(sup.Propose() == again);
  sup.Start(y0, m0);
  CHECK(Thrown([&] { sup.Report(y0, m0); }) == no_proposal);
  CHECK(sup.next_trial() == 1);
}

TEST_CASE("feedback of another length than the operators' n throws std::invalid_argument", "[learner][supervisor]") {
  // the faults before: Start with 10 samples proposed 20001 NaNs, Start with none read past
  // the end, a short Report read past the feedback
  const SyntheticRig rig;
  const TrialMeasures m{1.0, 10, 5.0};
  Supervisor sup(Ops());
  CHECK(Thrown([&] { sup.Start(std::vector<double>(10, 0.0), m); }) ==
        "invalid: Supervisor::Start: y_um has 10 samples, expected 20001");
  CHECK(Thrown([&] { sup.Start({}, m); }) == "invalid: Supervisor::Start: y_um has 0 samples, expected 20001");
  CHECK(Thrown([&] { sup.Propose(); }).rfind("logic: ", 0) == 0);  // still not started
  const std::vector<double> y0 = rig.Respond(std::vector<double>(kN, 0.0));
  sup.Start(y0, m);
  const std::vector<double> exec = sup.Propose();
  CHECK(Thrown([&] { sup.Report(std::vector<double>(10, 0.0), m); }) ==
        "invalid: Supervisor::Report: y_um has 10 samples, expected 20001");
  CHECK(Thrown([&] { sup.Report(std::vector<double>(kN + 1, 0.0), m); }) ==
        "invalid: Supervisor::Report: y_um has 20002 samples, expected 20001");
  // the proposal is still pending and judged as if nothing had happened
  Supervisor fresh(Ops());
  fresh.Start(y0, m);
  REQUIRE(fresh.Propose() == exec);
  const auto y1 = rig.Respond(exec);
  CheckSame(sup.Report(y1, m), fresh.Report(y1, m));
}

TEST_CASE("non-finite feedback and non-finite or negative measures throw std::invalid_argument", "[learner][supervisor]") {
  // the fault before: a NaN measure failed no comparison, so the trial came back safe and retained
  const SyntheticRig rig;
  const std::vector<double> y0 = rig.Respond(std::vector<double>(kN, 0.0));
  const TrialMeasures m{1.0, 10, 5.0};
  const double nan = std::nan(""), inf = HUGE_VAL;
  Supervisor sup(Ops());
  std::vector<double> bad = y0;
  bad[17] = nan;
  CHECK(Thrown([&] { sup.Start(bad, m); }) == "invalid: Supervisor::Start: y_um[17] is NaN");
  CHECK(Thrown([&] { sup.Start(y0, {nan, 10, 5.0}); }) ==
        "invalid: Supervisor::Start: measures.contact_loss_pct is NaN");
  CHECK(Thrown([&] { sup.Start(y0, {1.0, 10, -inf}); }) ==
        "invalid: Supervisor::Start: measures.peak_force_kN is -inf");
  sup.Start(y0, m);
  const std::vector<double> exec = sup.Propose();
  std::vector<double> y1 = rig.Respond(exec);
  bad = y1;
  bad[kN - 1] = inf;
  CHECK(Thrown([&] { sup.Report(bad, m); }) == "invalid: Supervisor::Report: y_um[20000] is inf");
  CHECK(Thrown([&] { sup.Report(y1, {1.0, 10, nan}); }) ==
        "invalid: Supervisor::Report: measures.peak_force_kN is NaN");
  CHECK(Thrown([&] { sup.Report(y1, {inf, 10, 5.0}); }) ==
        "invalid: Supervisor::Report: measures.contact_loss_pct is inf");
  CHECK(Thrown([&] { sup.Report(y1, {-0.5, 10, 5.0}); }) ==
        "invalid: Supervisor::Report: measures.contact_loss_pct is -0.5, must be >= 0");
  CHECK(Thrown([&] { sup.Report(y1, {1.0, -1, 5.0}); }) ==
        "invalid: Supervisor::Report: measures.reengagements is -1, must be >= 0");
  CHECK(Thrown([&] { sup.Report(y1, {1.0, 10, -2.0}); }) ==
        "invalid: Supervisor::Report: measures.peak_force_kN is -2, must be >= 0");
  // nothing was judged: the trial is still 1, and the valid report is a fresh supervisor's
  CHECK(sup.next_trial() == 1);
  Supervisor fresh(Ops());
  fresh.Start(y0, m);
  REQUIRE(fresh.Propose() == exec);
  CheckSame(sup.Report(y1, m), fresh.Report(y1, m));
  CHECK(sup.retained_input() == fresh.retained_input());
}

TEST_CASE("the operators refuse a grid of no samples, a rate that is not positive and a non-finite gain", "[learner][supervisor]") {
  const learner::Options o;
  CHECK(Thrown([&] { UpdateOperators(o, 0, kFs, 0.25); }) ==
        "invalid: UpdateOperators: n is 0, must be >= 1 (samples per trial)");
  CHECK(Thrown([&] { UpdateOperators(o, kN, 0.0, 0.25); }) ==
        "invalid: UpdateOperators: fs is 0, must be a positive, finite rate in Hz");
  CHECK(Thrown([&] { UpdateOperators(o, kN, std::nan(""), 0.25); }).rfind("invalid: ", 0) == 0);
  CHECK(Thrown([&] { UpdateOperators(o, kN, kFs, HUGE_VAL); }) ==
        "invalid: UpdateOperators: G_yu_kN_per_um is inf, must be finite");
  CHECK(Thrown([&] { UpdateOperators(o, 1, kFs, -0.25); }) == "none");
}
