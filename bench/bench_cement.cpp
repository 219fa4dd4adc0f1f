// cement: time to build a paper-sized sample (D 50 × H 100 mm from a 70-rock packing, ≈ 40
// rock bodies) at the default spacing (3 mm), scheme 3 at 26.5 % (the benchmark)
// and scheme 1 at 10 %, with the stages' times and the point counts as counters. The
// packing (tests/pd/sample/test_cement_packing.hpp) is made once, outside the timing, and cached in
// ./bench_cement_packing/ (delete it to remake it).
#include <benchmark/benchmark.h>

#include "../tests/pd/sample/test_cement_packing.hpp"
#include "pd/cement_sample.hpp"

namespace {

const pd::Model& bench_packing() {
  static const pd::Model m = [] {
    cement_test::PackingOptions o;  // spacing 3 mm, as mesh2points' default
    return cement_test::test_packing(o, "bench_cement_packing");
  }();
  return m;
}

void run(benchmark::State& state, const std::string& scheme, double fraction) {
  const pd::Model& packing = bench_packing();
  pd::CementSampleOptions o;
  o.scheme = scheme;
  o.cement.cement_fraction = fraction;
  pd::CementSummary s;
  std::size_t points = 0;
  for (auto _ : state) {
    const pd::Model m = pd::cement_sample(packing, o, &s);
    points = m.points.size();
  }
  state.counters["points"] = double(points);
  state.counters["rock_points"] = double(s.rock_points);
  state.counters["cement_points"] = double(s.cement_points);
  state.counters["rock_bodies"] = double(s.rocks_inside + s.rock_pieces);
  state.counters["cement_bodies"] = double(s.cement_bodies);
  state.counters["cement_fraction"] = s.cement_fraction;
  state.counters["rock_fraction"] = s.rock_fraction;
  state.counters["s_truncate"] = s.seconds_truncate;
  state.counters["s_booleans"] = s.geometry.seconds_booleans;
  state.counters["s_cement"] = s.seconds_cement;
  state.counters["s_points"] = s.seconds_points;
}

void BM_CementScheme3At26_5(benchmark::State& state) { run(state, "clogs-defects", 0.265); }
void BM_CementScheme1At10(benchmark::State& state) { run(state, "bonds", 0.10); }

}  // namespace

BENCHMARK(BM_CementScheme3At26_5)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_CementScheme1At10)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
